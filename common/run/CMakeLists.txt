# The run record: one struct, one summary.json writer and reader (FES, SVF processes, verdict).
fsvf_add_library(fsvf_run_record
  SOURCES run_record.cpp run_folder.cpp
  DEPS fsvf_common nlohmann_json::nlohmann_json)

fsvf_add_test(run_record_test
  SOURCES run_record_test.cpp
  DEPS fsvf_run_record)

# One run per run folder: created, emptied of a previous run, or refused (run_folder.hpp).
fsvf_add_test(run_folder_test SOURCES run_folder_test.cpp DEPS fsvf_run_record)
