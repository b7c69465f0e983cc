# Control: LQR (Riccati), position and attitude controllers, allocation. See docs/control.md.
# The `control:` parameters alone, so that the flight-software config does not link the controller.
fsvf_add_library(fsvf_control_params
  SOURCES control_params.cpp
  DEPS fsvf_common)

fsvf_add_library(fsvf_control
  SOURCES
    lqr.cpp
    drag_model.cpp
    disturbance_observer.cpp
    allocation.cpp
    position_controller.cpp
    attitude_controller.cpp
    controller.cpp
  DEPS fsvf_control_params fsvf_gnc_types fsvf_params fsvf_common Eigen3::Eigen)

fsvf_add_test(control_test
  SOURCES
    lqr_test.cpp
    allocation_test.cpp
    control_params_test.cpp
    controller_closed_loop_test.cpp
    controller_alloc_test.cpp
  DEPS fsvf_control fsvf_control_fixture)
