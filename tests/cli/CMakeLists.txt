# The exit-code contract of every executable and script (docs/exit_codes.md).
add_test(NAME cli:exit_codes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes.sh ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/cli_exit_codes
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(cli:exit_codes PROPERTIES LABELS "cli" TIMEOUT 300)
