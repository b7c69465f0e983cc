# One library per folder, its tests and executables, with explicit dependencies (no globbing).
#
#   fsvf_add_library(NAME SOURCES a.cpp b.cpp DEPS other_lib Eigen3::Eigen)
#   fsvf_add_test(NAME SOURCES a_test.cpp DEPS lib [LABELS slow])   # Catch2 v2, discovered by ctest
#   fsvf_add_executable(NAME SOURCES main.cpp DEPS lib)            # lands in build/bin
#
# Project code compiles with warnings as errors and reproducible floating point.

function(fsvf_target_defaults target)
  target_compile_options(${target} PRIVATE ${FSVF_WARNINGS} ${FSVF_FP_FLAGS})
  target_compile_definitions(${target} PRIVATE FSVF_VERSION="${PROJECT_VERSION}")
  # FSVF_GIT_REVISION: a call into the one generated file (common/version.hpp), not a -D string.
  target_compile_options(${target} PRIVATE -include ${CMAKE_SOURCE_DIR}/common/version.hpp)
endfunction()

function(fsvf_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  fsvf_target_defaults(${name})
endfunction()

function(fsvf_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  fsvf_target_defaults(${name})
endfunction()

# Catch2 v2 main lives in tests/catch_main.cpp, compiled once as fsvf_catch_main.
function(fsvf_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE fsvf_catch_main ${ARG_DEPS})
  fsvf_target_defaults(${name})
  set(props "")
  if(ARG_LABELS)
    set(props PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} ${props})
endfunction()
