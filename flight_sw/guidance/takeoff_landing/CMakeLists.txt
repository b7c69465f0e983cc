# Takeoff (mode 1) and landing (mode 3) reference generators. See docs/control.md.
fsvf_add_library(fsvf_takeoff_landing
  SOURCES takeoff_landing.cpp
  DEPS fsvf_gnc_types)

fsvf_add_test(takeoff_landing_test
  SOURCES takeoff_landing_test.cpp braking_descent_test.cpp
  DEPS fsvf_takeoff_landing fsvf_control fsvf_control_fixture)
