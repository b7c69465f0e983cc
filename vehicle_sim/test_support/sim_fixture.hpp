#pragma once
// Test fixture (never in production code) of the vehicle_sim tests: the DTV test vehicle, commands,
// stepping at the G&C rate.
#include <catch2/catch.hpp>

#include "common/msg/messages.hpp"
#include "common/params/vehicle_params.hpp"
#include "vehicle_sim/sim_mission.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::vsim::test {

inline constexpr TimeNs kDt = 10 * kNsPerMs;  // 100 Hz G&C step
inline constexpr double kG = 9.80665;

/// DTV single-engine numbers (beta = 0: no altitude thrust loss, so closed forms stay simple).
inline VehicleParams TestVehicle() {
  VehicleParams v;
  v.name = "test_dtv";
  v.mass = {61.6, 52.0, Vec3(1.2, 8.0, 8.0), 1.2};
  v.engine = {1, 130.0, 900.0, 600.0, 0.35, 4.0e-5, 0.0, 0.05, 5.0, 0.6};
  v.vanes = {30.0 * kDegToRad, 300.0 * kDegToRad, 0.03, 0.05};
  v.aero = {0.08, 0.45, 1.0 / 450.0, 0.1};
  return v;
}

inline msg::ActuatorCommand Cmd(double thrust_N, double dp = 0, double dy = 0, double dr = 0) {
  msg::ActuatorCommand c;
  c.thrust_cmd_N = thrust_N;
  c.vane_pitch_rad = dp;
  c.vane_yaw_rad = dy;
  c.vane_roll_rad = dr;
  return c;
}

/// A mission that starts 1000 m up with the engine running at thrust_N (tight tolerances: closed forms).
inline SimMissionParams Airborne(double thrust_N) {
  SimMissionParams m;
  m.header.pads = {{"takeoff", Vec3::Zero()}};
  m.touchdown_pad = "takeoff";
  m.integrator.rel_tol = m.integrator.abs_tol = 1e-10;
  m.initial.r_I_m = Vec3(1000, 0, 0);
  m.initial.engine_running = true;
  m.initial.thrust_N = thrust_N;
  return m;
}

/// Advances at the G&C rate with a constant command; every step must be kOk.
inline void RunTo(VehicleSimulator& sim, TimeNs t_end, const msg::ActuatorCommand& c) {
  while (sim.Now() < t_end) REQUIRE(sim.Advance(sim.Now() + kDt, c) == StepStatus::kOk);
}

}  // namespace fsvf::vsim::test
