# The FES: vehicle simulator + flight software in one process (deterministic, faster than real time).
fsvf_add_library(fsvf_fes
  SOURCES fes_runner.cpp
  DEPS fsvf_mission_file fsvf_verdict fsvf_vehicle_sim fsvf_flight_software fsvf_fsw_run_outputs fsvf_plan_record
       fsvf_planner fmt::fmt
       nlohmann_json::nlohmann_json)

fsvf_add_executable(fes
  SOURCES fes_main.cpp
  DEPS fsvf_fes fsvf_mat)
