# The run record: one struct, one summary.json writer and reader (FES, SVF processes, verdict).
fsvf_add_library(fsvf_run_record
  SOURCES run_record.cpp
  DEPS fsvf_common nlohmann_json::nlohmann_json)

fsvf_add_test(run_record_test
  SOURCES run_record_test.cpp
  DEPS fsvf_run_record)
