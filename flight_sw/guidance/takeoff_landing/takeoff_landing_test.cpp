#include "flight_sw/guidance/takeoff_landing/takeoff_landing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <catch2/catch.hpp>

#include "flight_sw/test_support/dtv_sim_fixture.hpp"
#include "flight_sw/control/controller.hpp"

using namespace fsvf;
using namespace fsvf::guidance;
using gnc::NavState;
using gnc::PositionReference;

namespace {
gnc::NavState At(const Vec3& r, const Vec3& v = Vec3::Zero()) {
  gnc::NavState n;
  n.r_I_m = r;
  n.v_I_mps = v;
  n.mass_kg = 61.6;
  return n;
}
const Vec3 kPad(0.0, -100.0, 50.0);
}  // namespace

TEST_CASE("takeoff reference: climb rate over the pad, no vertical position error",
          "[takeoff_landing]") {
  const TakeoffParams tp;  // 3 m/s up to 4.5 m
  const gnc::PositionReference ref = TakeoffReference(tp, kPad, At(Vec3(1.2, -100.3, 50.4)));
  CHECK(ref.v_I_mps.x() == 3.0);
  CHECK(ref.v_I_mps.y() == 0.0);
  CHECK(ref.v_I_mps.z() == 0.0);
  CHECK(ref.r_I_m.x() == 1.2);  // follows the vehicle: pure vertical speed reference
  CHECK(ref.r_I_m.y() == -100.0);
  CHECK(ref.r_I_m.z() == 50.0);
  CHECK(ref.a_I_mps2.norm() == 0.0);
  // At the end altitude the reference holds it.
  const gnc::PositionReference top = TakeoffReference(tp, kPad, At(Vec3(4.6, -100.0, 50.0)));
  CHECK(top.r_I_m.x() == 4.5);
  CHECK(top.v_I_mps.x() == 0.0);
}

TEST_CASE("landing reference: hold the pad and descend; only null lateral velocity if unreachable",
          "[takeoff_landing]") {
  const LandingParams lp;  // 0.5 m/s
  const gnc::NavState nav = At(Vec3(3.0, -98.0, 51.0), Vec3(-0.4, 0.3, -0.2));
  const gnc::PositionReference hold = LandingReference(lp, kPad, nav, true);
  CHECK(hold.v_I_mps == Vec3(-0.5, 0.0, 0.0));
  CHECK(hold.r_I_m == Vec3(3.0, -100.0, 50.0));
  const gnc::PositionReference free = LandingReference(lp, kPad, nav, false);
  CHECK(free.v_I_mps == Vec3(-0.5, 0.0, 0.0));
  CHECK(free.r_I_m == nav.r_I_m);  // no position error on any axis
}

TEST_CASE("closed loop from idle: takeoff climbs at the reference rate over the pad",
          "[takeoff_landing][closed_loop]") {
  const VehicleParams p = control::testsim::DtvParams();
  control::Controller ctrl(p, control::ControlParams{});  // stateful: observer and thrust gain as in flight
  const Vec3 pad = Vec3::Zero();
  control::testsim::SimState s = control::testsim::HoverState(p, pad);
  s.thrust_N = s.mass_kg * 9.80665;  // engine at lift-off thrust
  const TakeoffParams tp;
  const auto log = control::testsim::RunClosedLoop(
      p, ctrl, {}, s, 3.0, [&](double, const gnc::NavState& nav) { return TakeoffReference(tp, pad, nav); });
  // Spool lag (0.35 s, 600 N/s) and the 900 N limit: the climb rate is reached after ~1.2 s with a
  // ~12 % overshoot, then the end altitude (4.5 m, ~2.05 s) is held, laterally over the pad.
  double max_lateral = 0.0, max_vz = 0.0;
  for (const auto& smp : log) {
    max_lateral = std::max(max_lateral, std::hypot(smp.s.r_I_m.y(), smp.s.r_I_m.z()));
    max_vz = std::max(max_vz, smp.s.v_I_mps.x());
    if (smp.t_s >= 1.2 && smp.s.r_I_m.x() < 4.5) CHECK(smp.s.v_I_mps.x() == Approx(3.0).margin(0.4));
    CHECK(smp.s.r_I_m.x() > -1e-3);  // never sinks below the pad
  }
  INFO("max climb rate " << max_vz << " m/s");
  CHECK(max_vz < 3.5);
  CHECK(max_lateral < 0.01);
  CHECK(log.back().s.r_I_m.x() > 4.5);
  CHECK(log.back().s.r_I_m.x() < 6.5);
}

TEST_CASE("closed loop: landing from 4 m with a 1 m offset touches down on the pad at 0.5 m/s",
          "[takeoff_landing][closed_loop]") {
  const VehicleParams p = control::testsim::DtvParams();
  control::Controller ctrl(p, control::ControlParams{});  // stateful: observer and thrust gain as in flight
  const LandingParams lp;
  for (const bool reachable : {true, false}) {
    control::testsim::SimState s = control::testsim::HoverState(p, kPad + Vec3(4.0, 0.6, -0.8));
    s.mass_kg = 55.0;
    s.thrust_N = 55.0 * 9.80665;
    s.v_I_mps = Vec3(0.0, 0.3, 0.0);  // drifting East
    const auto log = control::testsim::RunClosedLoop(
        p, ctrl, {}, s, 12.0,
        [&](double, const gnc::NavState& nav) { return LandingReference(lp, kPad, nav, reachable); });
    // Touchdown: first sample at or below the ground.
    auto it = std::find_if(log.begin(), log.end(), [](const auto& smp) { return smp.s.r_I_m.x() <= 0.0; });
    REQUIRE(it != log.end());
    const double lateral = std::hypot(it->s.r_I_m.y() - kPad.y(), it->s.r_I_m.z() - kPad.z());
    INFO("reachable " << reachable << ": touchdown at t " << it->t_s << " s, lateral error " << lateral
                      << " m, vz " << it->s.v_I_mps.x() << " m/s");
    CHECK(it->s.v_I_mps.x() == Approx(-0.5).margin(0.02));
    CHECK(it->t_s > 7.0);
    if (reachable) {
      CHECK(lateral < 0.05);
    } else {
      // No position hold: the drift is stopped, the offset stays (> 1 m from the pad).
      CHECK(lateral > 1.0);
      CHECK(std::hypot(it->s.v_I_mps.y(), it->s.v_I_mps.z()) < 0.02);
    }
    CHECK(control::testsim::Tilt(it->s.q_BI) < 1.0 * kDegToRad);
  }
}
