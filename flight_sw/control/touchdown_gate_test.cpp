// Unit tests of the touchdown gate (touchdown_gate.hpp): thresholds, hysteresis, the recovery time,
// the commit height and the hold-time bound, against hand-computed values; and its use in
// Controller::Step (the vertical speed reference while holding, no change while it is open).
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "common/math/rotation.hpp"
#include "flight_sw/control/controller.hpp"
#include "flight_sw/control/touchdown_gate.hpp"
#include "flight_sw/test_support/dtv_sim_fixture.hpp"

using namespace fsvf;
using namespace fsvf::control;

namespace {
// Upright, still, over the pad at 1.2 m: below every open threshold.
TouchdownGateInput Calm(double height_m = 1.2) {
  TouchdownGateInput in;
  in.height_above_pad_m = height_m;
  in.tilt_rad = 1.0 * kDegToRad;
  in.rate_radps = 1.0 * kDegToRad;
  in.offset_m = 0.05;
  in.speed_mps = 0.05;
  return in;
}
constexpr double kDt = 0.01;
}  // namespace

TEST_CASE("touchdown gate: each close and open threshold, hand values", "[control][touchdown_gate]") {
  const TouchdownGateParams p;  // close 10 deg, 10 deg/s, 0.5 m, 0.4 m/s; open 7 deg, 5 deg/s, 0.3 m, 0.2 m/s
  CHECK_FALSE(TouchdownGateDisturbed(p, Calm()));
  CHECK(TouchdownGateSteady(p, Calm()));
  struct Case {
    double TouchdownGateInput::*field;
    double close, open;
  };
  for (const Case c : {Case{&TouchdownGateInput::tilt_rad, 10.0 * kDegToRad, 7.0 * kDegToRad},
                       Case{&TouchdownGateInput::rate_radps, 10.0 * kDegToRad, 5.0 * kDegToRad},
                       Case{&TouchdownGateInput::offset_m, 0.5, 0.3},
                       Case{&TouchdownGateInput::speed_mps, 0.4, 0.2}}) {
    TouchdownGateInput in = Calm();
    in.*(c.field) = c.close * 1.001;  // just above close: disturbed, not steady
    CHECK(TouchdownGateDisturbed(p, in));
    CHECK_FALSE(TouchdownGateSteady(p, in));
    in.*(c.field) = c.close * 0.999;  // between open and close (the hysteresis band): neither
    CHECK_FALSE(TouchdownGateDisturbed(p, in));
    CHECK_FALSE(TouchdownGateSteady(p, in));
    in.*(c.field) = c.open * 0.999;   // just below open: steady
    CHECK(TouchdownGateSteady(p, in));
    in.*(c.field) = std::numeric_limits<double>::quiet_NaN();  // not a number: disturbed, never steady
    CHECK(TouchdownGateDisturbed(p, in));
    CHECK_FALSE(TouchdownGateSteady(p, in));
  }
}

TEST_CASE("touchdown gate: closes on a push, reopens after recover_s steady, hysteresis",
          "[control][touchdown_gate]") {
  const TouchdownGateParams p;  // recover_s 1
  TouchdownGateState s;
  s = UpdateTouchdownGate(p, s, Calm(), kDt);
  CHECK_FALSE(s.holding);
  TouchdownGateInput pushed = Calm();
  pushed.speed_mps = 0.6;
  s = UpdateTouchdownGate(p, s, pushed, kDt);
  REQUIRE(s.holding);
  CHECK(s.holds == 1u);
  // In the hysteresis band (0.3 m/s: below close, above open) the hold goes on and does not count
  // as recovery, however long.
  TouchdownGateInput band = Calm();
  band.speed_mps = 0.3;
  for (int k = 0; k < 300; ++k) s = UpdateTouchdownGate(p, s, band, kDt);
  CHECK(s.holding);
  CHECK(s.steady_s == 0.0);
  // 99 steady periods (0.99 s): still holding; one disturbed sample restarts the count.
  for (int k = 0; k < 99; ++k) s = UpdateTouchdownGate(p, s, Calm(), kDt);
  CHECK(s.holding);
  CHECK(s.steady_s == Approx(0.99).margin(1e-9));
  s = UpdateTouchdownGate(p, s, band, kDt);
  CHECK(s.steady_s == 0.0);
  for (int k = 0; k < 99; ++k) s = UpdateTouchdownGate(p, s, Calm(), kDt);
  CHECK(s.holding);
  s = UpdateTouchdownGate(p, s, Calm(), kDt);  // the 100th steady period: 1.00 s
  CHECK_FALSE(s.holding);
  // Held from the first period after the close: 300 + 99 + 1 + 100 periods.
  CHECK(s.held_total_s == Approx(5.0).margin(1e-9));
  // Open again, a value in the band does not close it (only above close does).
  s = UpdateTouchdownGate(p, s, band, kDt);
  CHECK_FALSE(s.holding);
  s = UpdateTouchdownGate(p, s, pushed, kDt);
  CHECK(s.holding);
  CHECK(s.holds == 2u);
}

TEST_CASE("touchdown gate: the total hold time is bounded, then it lands anyway",
          "[control][touchdown_gate]") {
  TouchdownGateParams p;
  p.hold_max_s = 3.0;
  TouchdownGateInput pushed = Calm();
  pushed.tilt_rad = 12.0 * kDegToRad;
  TouchdownGateState s = UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt);
  REQUIRE(s.holding);
  int periods = 0;
  while (s.holding && periods < 10000) {
    s = UpdateTouchdownGate(p, s, pushed, kDt);
    ++periods;
  }
  CHECK(periods == 300);  // 3 s of 10 ms periods
  CHECK(s.exhausted);
  CHECK(s.held_total_s == Approx(3.0).margin(1e-9));
  for (int k = 0; k < 100; ++k) s = UpdateTouchdownGate(p, s, pushed, kDt);
  CHECK_FALSE(s.holding);  // no new hold in this landing
  // A new landing (no height: not landing) starts a fresh account.
  s = UpdateTouchdownGate(p, s, TouchdownGateInput{}, kDt);
  CHECK_FALSE(s.exhausted);
  CHECK(s.held_total_s == 0.0);
  s = UpdateTouchdownGate(p, s, pushed, kDt);
  CHECK(s.holding);
}

TEST_CASE("touchdown gate: acts between the commit height and its height only",
          "[control][touchdown_gate]") {
  const TouchdownGateParams p;  // height 2 m, commit 0.5 m
  TouchdownGateInput pushed = Calm();
  pushed.rate_radps = 20.0 * kDegToRad;
  pushed.height_above_pad_m = 2.05;  // above the gate
  CHECK_FALSE(UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt).holding);
  pushed.height_above_pad_m = 1.95;
  CHECK(UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt).holding);
  pushed.height_above_pad_m = 0.45;  // committed: no new hold
  CHECK_FALSE(UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt).holding);
  // A hold begun above the commit height goes on below it (the vehicle is stopping there).
  pushed.height_above_pad_m = 0.55;
  TouchdownGateState s = UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt);
  pushed.height_above_pad_m = 0.40;
  s = UpdateTouchdownGate(p, s, pushed, kDt);
  CHECK(s.holding);
  pushed.height_above_pad_m = std::nullopt;  // not landing: reset
  s = UpdateTouchdownGate(p, s, pushed, kDt);
  CHECK_FALSE(s.holding);
  CHECK(s.holds == 0u);
  TouchdownGateParams off = p;
  off.enabled = false;
  pushed.height_above_pad_m = 1.0;
  CHECK_FALSE(UpdateTouchdownGate(off, TouchdownGateState{}, pushed, kDt).holding);
  // The hold speed: climb_rate_mps (0.3) below climb_below_m (1 m), else 0.
  CHECK(TouchdownGateHoldVerticalSpeed(p, 0.99) == 0.3);
  CHECK(TouchdownGateHoldVerticalSpeed(p, 1.0) == 0.0);
  CHECK(TouchdownGateHoldVerticalSpeed(p, 1.5) == 0.0);
}

TEST_CASE("controller: the gate stops the descent while the vehicle is pushed, else no change",
          "[control][touchdown_gate]") {
  const VehicleParams vp = testsim::DtvParams();
  const gnc::EngineLimits lim{vp.engine.thrust_min_N, vp.engine.thrust_max_N,
                              vp.vanes.deflection_max_rad};
  gnc::NavState nav;
  nav.r_I_m = Vec3(1.2, 0.0, 0.0);
  nav.v_I_mps = Vec3(-0.5, 0.0, 0.0);
  nav.mass_kg = vp.mass.mass_wet_kg;
  nav.thrust_N = nav.mass_kg * 9.80665;
  gnc::PositionReference ref;
  ref.r_I_m = nav.r_I_m;
  ref.v_I_mps = Vec3(-0.5, 0.0, 0.0);
  ControlParams off_params;
  off_params.touchdown_gate.enabled = false;
  // Calm: the same command as without the gate, bit for bit.
  Controller with_gate(vp, ControlParams{});
  Controller without(vp, off_params);
  for (int k = 0; k < 5; ++k) {
    nav.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    const ControlOutput a = with_gate.Step(ref, nav, lim, Vec3::Zero(), 1.2);
    const ControlOutput b = without.Step(ref, nav, lim, Vec3::Zero(), 1.2);
    CHECK_FALSE(a.touchdown_gate_holding);
    CHECK(a.thrust_cmd_N == b.thrust_cmd_N);
    CHECK(a.force_des_I_N == b.force_des_I_N);
  }
  // Pushed sideways at 1 m/s: the gate holds, the vertical speed reference is 0 (1.2 m is above
  // climb_below_m), so the vertical force is that of the law with v_ref_up = 0.
  nav.v_I_mps = Vec3(-0.5, 1.0, 0.0);
  gnc::PositionReference held = ref;
  held.v_I_mps.x() = 0.0;
  Controller gated(vp, ControlParams{});
  Controller plain(vp, off_params);
  for (int k = 0; k < 5; ++k) {
    nav.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    const ControlOutput a = gated.Step(ref, nav, lim, Vec3::Zero(), 1.2);
    // The gate's height (2 m) for the cap while holding: the same command as the plain law
    // asked for v_up = 0 at 2 m.
    const ControlOutput b = plain.Step(held, nav, lim, Vec3::Zero(), 2.0);
    CHECK(a.touchdown_gate_holding);
    CHECK(a.force_des_I_N.x() == b.force_des_I_N.x());
    CHECK(a.thrust_cmd_N == b.thrust_cmd_N);
  }
  CHECK(gated.TouchdownGate().holds == 1u);
}

TEST_CASE("touchdown gate: a hold goes on when the vehicle drifts above the gate's height",
          "[control][touchdown_gate]") {
  // RTG-fault-single-0105: a hold begun at 1.997 m ended at 2.06 m, the descent resumed, and the
  // gate closed again 10-30 ms later: 47 hold/resume pairs in 1.1 s.
  const TouchdownGateParams p;  // height 2 m
  TouchdownGateInput pushed = Calm();
  pushed.speed_mps = 1.0;
  pushed.height_above_pad_m = 1.99;
  TouchdownGateState s = UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt);
  REQUIRE(s.holding);
  pushed.height_above_pad_m = 2.06;
  s = UpdateTouchdownGate(p, s, pushed, kDt);
  CHECK(s.holding);
  CHECK(s.holds == 1u);
  // It ends on recovery, as below the gate.
  TouchdownGateInput calm = Calm();
  calm.height_above_pad_m = 2.06;
  for (int k = 0; k < 101; ++k) s = UpdateTouchdownGate(p, s, calm, kDt);
  CHECK_FALSE(s.holding);
  // A non-finite height ends it.
  pushed.height_above_pad_m = 1.5;
  s = UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt);
  REQUIRE(s.holding);
  pushed.height_above_pad_m = std::nan("");
  CHECK_FALSE(UpdateTouchdownGate(p, s, pushed, kDt).holding);
}

TEST_CASE("touchdown gate: no hold starts while the reference taxis sideways (a divert)",
          "[control][touchdown_gate]") {
  const TouchdownGateParams p;  // speed_open 0.2 m/s
  TouchdownGateInput pushed = Calm();
  pushed.rate_radps = 20.0 * kDegToRad;
  pushed.ref_speed_mps = 1.5;  // divert_speed_mps
  CHECK_FALSE(UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt).holding);
  pushed.ref_speed_mps = std::nextafter(p.speed_open_mps, 0.0);
  CHECK(UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt).holding);
  pushed.ref_speed_mps = std::nan("");  // not a number: no hold starts either
  CHECK_FALSE(UpdateTouchdownGate(p, TouchdownGateState{}, pushed, kDt).holding);
}
