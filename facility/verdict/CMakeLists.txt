# Pass criteria of a mission and the verdict of a run (FES and SVF judged by the same code).
fsvf_add_library(fsvf_verdict
  SOURCES pass_criteria.cpp
  DEPS fsvf_params fsvf_run_record fmt::fmt nlohmann_json::nlohmann_json)

fsvf_add_test(verdict_test
  SOURCES pass_criteria_test.cpp
  DEPS fsvf_verdict)

fsvf_add_executable(svf_verdict
  SOURCES svf_verdict_main.cpp
  DEPS fsvf_mission_file fsvf_run_record)
