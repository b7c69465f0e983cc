# Control: LQR (Riccati), position and attitude controllers, allocation. See docs/control.md.
fsvf_add_library(fsvf_control
  SOURCES
    lqr.cpp
    control_types.cpp
    control_params.cpp
    drag_model.cpp
    allocation.cpp
    position_controller.cpp
    attitude_controller.cpp
    controller.cpp
  DEPS fsvf_params fsvf_common Eigen3::Eigen)

fsvf_add_test(control_test
  SOURCES
    lqr_test.cpp
    allocation_test.cpp
    control_params_test.cpp
    controller_closed_loop_test.cpp
    controller_alloc_test.cpp
  DEPS fsvf_control)
