# A mission file read whole by the facility (simulator part, flight-software part, pass criteria).
fsvf_add_library(fsvf_mission_file
  SOURCES mission_file.cpp
  DEPS fsvf_params fsvf_vehicle_sim fsvf_fsw_config fsvf_verdict fsvf_run_record)
