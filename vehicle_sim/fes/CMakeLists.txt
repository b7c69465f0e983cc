# The FES: vehicle simulator + flight software in one process (deterministic, faster than real time).
fsvf_add_library(fsvf_fes
  SOURCES fes_runner.cpp pass_criteria.cpp
  DEPS fsvf_vehicle_sim fsvf_flight_software fsvf_plan_record fsvf_executive_fsw fmt::fmt nlohmann_json::nlohmann_json)

fsvf_add_executable(fes
  SOURCES fes_main.cpp
  DEPS fsvf_fes)

fsvf_add_executable(fes_bench
  SOURCES bench_main.cpp
  DEPS fsvf_fes)

fsvf_add_executable(svf_verdict
  SOURCES svf_verdict_main.cpp
  DEPS fsvf_fes)

fsvf_add_test(fes_pass_criteria_test
  SOURCES pass_criteria_test.cpp
  DEPS fsvf_fes)
