# The flight_sw process (SVF): topology.cpp wires core, solver, link and logs.
# Live progress lines of a run (flight_sw --progress), from the flight log rows.
fsvf_add_library(fsvf_fsw_progress
  SOURCES progress.cpp
  DEPS fsvf_flight_log fsvf_mode_selector fsvf_params fmt::fmt)

fsvf_add_executable(flight_sw
  SOURCES main.cpp topology.cpp
  DEPS fsvf_executive_fsw fsvf_fsw_run_outputs fsvf_plan_record fsvf_params fsvf_fsw_config fsvf_link fsvf_mat
       fsvf_fsw_progress nlohmann_json::nlohmann_json)

fsvf_add_test(fsw_progress_test SOURCES progress_test.cpp DEPS fsvf_fsw_progress)
