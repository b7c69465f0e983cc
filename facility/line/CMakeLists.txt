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
