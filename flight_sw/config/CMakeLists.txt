# Flight-software parameters (the `flight_sw:` section of a mission file).
fsvf_add_library(fsvf_fsw_config
  SOURCES flight_sw_params.cpp
  DEPS fsvf_common fsvf_params fsvf_control_params fsvf_optimal_guidance)

fsvf_add_test(fsw_config_test
  SOURCES flight_sw_params_test.cpp
  DEPS fsvf_fsw_config)
