add_library(fsvf_catch_main STATIC catch_main.cpp)
target_link_libraries(fsvf_catch_main PUBLIC Catch2::Catch2)
