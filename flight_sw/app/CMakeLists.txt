# The flight_sw process (SVF): topology.cpp wires core, solver, link and logs.
fsvf_add_executable(flight_sw
  SOURCES main.cpp topology.cpp
  DEPS fsvf_executive_fsw fsvf_fsw_run_outputs fsvf_plan_record fsvf_params fsvf_fsw_config fsvf_link fsvf_mat
       nlohmann_json::nlohmann_json)
