# Test fixtures of the flight-software tests (never linked into production code; fsw_bench, a
# measurement tool, uses the kinematic vehicle).
#   fsvf_alloc_counter:   allocation counter at the allocator (replaces malloc & co. in the executable)
#   fsvf_control_fixture: independent 6-DoF truth model and the DTV design model
#   fsvf_fsw_fixture:     DTV with engine start-up, three-pad mission, the kinematic vehicle
fsvf_add_library(fsvf_alloc_counter
  SOURCES alloc_counter.cpp
  DEPS)

fsvf_add_library(fsvf_control_fixture
  SOURCES dtv_sim_fixture.cpp
  DEPS fsvf_control fsvf_params)

fsvf_add_library(fsvf_fsw_fixture
  SOURCES flight_sw_fixture.cpp
  DEPS fsvf_control_fixture fsvf_fsw_config fsvf_flight_log fsvf_gnc_types fsvf_params)

fsvf_add_test(alloc_counter_test
  SOURCES alloc_counter_test.cpp
  DEPS fsvf_alloc_counter Eigen3::Eigen)
