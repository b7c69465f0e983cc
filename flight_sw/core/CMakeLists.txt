# Flight log (row struct, CSV) and the FlightSoftware composition (MVM -> guidance -> control).
fsvf_add_library(fsvf_flight_log
  SOURCES flight_log.cpp
  DEPS fsvf_common)

fsvf_add_library(fsvf_flight_software
  SOURCES flight_software.cpp
  DEPS fsvf_flight_log fsvf_mvm fsvf_control fsvf_takeoff_landing fsvf_optimal_guidance fsvf_planner
       fsvf_gnc_types)

fsvf_add_library(fsvf_plan_record
  SOURCES plan_record.cpp
  DEPS fsvf_flight_software fsvf_fsw_config nlohmann_json::nlohmann_json)

fsvf_add_test(flight_log_test
  SOURCES flight_log_test.cpp
  DEPS fsvf_flight_log)

# fsvf_alloc_counter replaces malloc & co. and operator new of this test executable (allocation count).
fsvf_add_test(flight_software_test
  SOURCES flight_software_test.cpp
  DEPS fsvf_flight_software fsvf_alloc_counter fsvf_fsw_fixture)

# The flight software's half of a run record and its run-folder files (FES and flight_sw process).
fsvf_add_library(fsvf_fsw_run_outputs
  SOURCES fsw_run_outputs.cpp
  DEPS fsvf_flight_software fsvf_plan_record fsvf_run_record nlohmann_json::nlohmann_json)
