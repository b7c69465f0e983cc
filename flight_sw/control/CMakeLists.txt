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
    touchdown_gate.cpp
  DEPS fsvf_control_params fsvf_gnc_types fsvf_params fsvf_common Eigen3::Eigen)

fsvf_add_test(control_test
  SOURCES
    lqr_test.cpp
    allocation_test.cpp
    control_params_test.cpp
    controller_closed_loop_test.cpp
    controller_alloc_test.cpp
    touchdown_gate_test.cpp
  DEPS fsvf_control fsvf_control_fixture)

# Issue 13, the touchdown gate in closed loop on the simulator (the FES): a 15 m/s gust at 1.2 m
# height in the landing. Registered here, beside the gate, since it is the gate's own mission test;
# `:gate_off` flies it with the gate off and expects the verdict fail (the mission needs the gate).
if(NOT FSVF_FLIGHT_SIDE_ONLY)
  set(_gust_mission ${CMAKE_SOURCE_DIR}/config/missions/wind_gust_touchdown_single.yaml)
  add_test(NAME mission:wind_gust_touchdown_single
           COMMAND $<TARGET_FILE:fes> --mission ${_gust_mission}
                   --out ${CMAKE_BINARY_DIR}/out/missions/wind_gust_touchdown_single --no-plot)
  set_tests_properties(mission:wind_gust_touchdown_single PROPERTIES LABELS mission TIMEOUT 120)
  add_test(NAME mission:wind_gust_touchdown_single:gate_off
           COMMAND $<TARGET_FILE:fes> --mission ${_gust_mission}
                   --set flight_sw.control.touchdown_gate.enabled=false
                   --out ${CMAKE_BINARY_DIR}/out/missions/wind_gust_touchdown_single_gate_off --no-plot)
  # The verdict line of a fail (exit 1); a bad input (exit 2) or a crash prints no such line.
  set_tests_properties(mission:wind_gust_touchdown_single:gate_off PROPERTIES LABELS mission
                       TIMEOUT 120 PASS_REGULAR_EXPRESSION "\\(FES\\): fail: ")
endif()
