# The line emulator: an RS232 line (pacing at 10 bits per byte, bit errors, byte drops, latency,
# jitter) between the two SVF processes. A pure core (line_model) and its thin adapter.
fsvf_add_library(fsvf_line
  SOURCES line_model.cpp
  DEPS fsvf_common)

fsvf_add_executable(line_emulator
  SOURCES line_main.cpp
  DEPS fsvf_line nlohmann_json::nlohmann_json)

fsvf_add_test(line_model_test
  SOURCES line_model_test.cpp
  DEPS fsvf_line)

# The SVF through the emulator (scripts/svf --line): lockstep stays bit for bit with the FES,
# real time at 115200 baud is an invalid run with counted late/stale commands. Uses this build's bin.
foreach(c IN ITEMS lockstep_udp lockstep_pty lockstep_udp_ber realtime_115200 realtime_pty_kill_sim)
  add_test(NAME line:svf_${c}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/line_svf_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_BINARY_DIR}/line_svf/${c} ${c}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(line:svf_${c} PROPERTIES LABELS "svf" TIMEOUT 180 RUN_SERIAL TRUE)
endforeach()
