add_library(fsvf_catch_main STATIC catch_main.cpp)
target_link_libraries(fsvf_catch_main PUBLIC Catch2::Catch2)

# The suite runs what it lists: each ctest entry of a Catch2 executable runs exactly one test case and
# each test case has one entry (cmake/catch_add_tests.cmake writes them). A test tool, not a module.
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(catch_entries_check architecture/catch_entries_check.cpp)
  target_link_libraries(catch_entries_check PRIVATE fsvf_common nlohmann_json::nlohmann_json)
  fsvf_target_defaults(catch_entries_check)
  add_test(NAME architecture:catch_entries_run_one_case_each
           COMMAND catch_entries_check --ctest ${CMAKE_CTEST_COMMAND} --build-dir ${CMAKE_BINARY_DIR})
  set_tests_properties(architecture:catch_entries_run_one_case_each PROPERTIES LABELS architecture TIMEOUT 300)
endif()
