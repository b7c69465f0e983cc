#include "flight_sw/mvm/target_manager.hpp"
#include "flight_sw/mvm/feasibility_monitor.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "flight_sw/test_support/flight_sw_fixture.hpp"

using namespace fsvf;
using namespace fsvf::mvm;
using fsw::test::DtvVehicle;
using fsw::test::ThreePadParams;

namespace {

const gnc::EngineLimits kNominal{130.0, 900.0, 30.0 * kDegToRad};

// Analytic straight-line plan: r(t) = r0 + v t, constant v, hover thrust, mass burning at 0.1 kg/s.
guidance::Trajectory Line(const Vec3& r0, const Vec3& v, double tf_s) {
  guidance::Trajectory tr;
  for (int i = 0; i <= 10; ++i) {
    const double t = tf_s * i / 10.0;
    guidance::TrajectoryPoint p;
    p.t_s = t;
    p.r_I_m = r0 + v * t;
    p.v_I_mps = v;
    p.thrust_I_N = Vec3(600.0, 0.0, 0.0);
    p.mass_kg = 60.0 - 0.1 * t;
    tr.points.push_back(p);
  }
  return tr;
}

guidance::SolveResult ResultOf(const guidance::Trajectory& tr,
                               guidance::ProblemKind kind = guidance::ProblemKind::kMinFuel,
                               double landing_error_m = 0.0) {
  guidance::SolveResult r;
  r.landing_error_m = landing_error_m;
  r.status = guidance::SolveStatus::kSuccess;
  r.kind = kind;
  r.trajectory = tr;
  r.tf_s = tr.points.back().t_s;
  return r;
}

struct Flying {
  TargetManager tm;
  guidance::Trajectory plan;
  TimeNs t0 = 10 * kNsPerSecond;

  explicit Flying(const fsw::FlightSwParams& p, Phase phase = Phase::kAscent)
      : tm(DtvVehicle(), p), plan(Line(Vec3(10, 0, 0), Vec3(2, 0, 0), 20.0)) {
    PlanSpec s;
    s.reason = ReplanReason::kFirstPlan;
    s.phase = phase;
    s.limits = kNominal;
    tm.OnPlanApplied(s, ResultOf(plan), t0);
  }
  // On-plan state at t (seconds after t0), with optional deviations.
  TargetManagerInput At(double t_s, const Vec3& dr = Vec3::Zero(), const Vec3& dv = Vec3::Zero()) {
    TargetManagerInput in;
    in.t_ns = t0 + SecondsToNs(t_s);
    in.r_I_m = Vec3(10 + 2 * t_s, 0, 0) + dr;
    in.v_I_mps = Vec3(2, 0, 0) + dv;
    in.mass_kg = 60.0 - 0.1 * t_s;
    in.limits = kNominal;
    in.plan = &plan;
    in.plan_t0_ns = t0;
    return in;
  }
};

}  // namespace

TEST_CASE("First plan starts over the pad at the takeoff end state and goes to the ascent target",
          "[mvm][target_manager]") {
  const fsw::FlightSwParams p = ThreePadParams();
  TargetManager tm(DtvVehicle(), p);
  // Engine still off: the frame reports no ranges; the design model's are used.
  const PlanSpec s = tm.FirstPlan(kNsPerSecond, 61.6, gnc::EngineLimits{0, 0, 0});
  CHECK(s.reason == ReplanReason::kFirstPlan);
  CHECK(s.phase == Phase::kAscent);
  CHECK(s.t_apply_ns == kNsPerSecond + 3 * kNsPerSecond);  // + engine startup time
  const guidance::OptimalProblem& q = s.problem;
  CHECK(q.r0_I_m.isApprox(Vec3(4.5, 0, 0)));
  CHECK(q.v0_I_mps.isApprox(Vec3(3.0, 0, 0)));
  // Hover thrust of the mass left after 1.5 s of takeoff at ~m g: 61.6 (1 - 4e-5 g 1.5).
  const double m_end = 61.6 * (1.0 - 4e-5 * 9.80665 * 1.5);
  CHECK(q.mass_kg == Approx(m_end));
  CHECK(q.thrust0_I_N.x() == Approx(m_end * 9.80665));
  CHECK(q.thrust0_I_N.tail<2>().norm() == 0.0);
  CHECK(q.rf_I_m.isApprox(Vec3(100, -50, 25)));
  CHECK(q.vf_I_mps.norm() == 0.0);
  CHECK(q.thrust_min_N == 130.0);
  CHECK(q.thrust_max_N == 900.0);
  // Dry mass + the landing reserve: 1.5 alpha m_dry g (4 m / 0.5 m/s) = 0.245 kg.
  CHECK(q.mass_dry_kg == Approx(52.0 + 1.5 * 4e-5 * 52.0 * 9.80665 * 8.0));
  CHECK(q.alpha_s_per_m == 4e-5);
  CHECK_FALSE(q.enable_glide_slope);  // the cone is for the way down
  CHECK(q.gravity_I_mps2.isApprox(Vec3(-9.80665, 0, 0)));
}

TEST_CASE("Phase change: the descent plan is requested so that it starts where the ascent ends",
          "[mvm][target_manager]") {
  Flying f(ThreePadParams());
  // Before end - lead: nothing to do (on the plan).
  CHECK_FALSE(f.tm.Update(f.At(19.0)).has_value());
  const auto s = f.tm.Update(f.At(19.5));  // 19.5 + 0.5 lead = plan end
  REQUIRE(s.has_value());
  CHECK(s->reason == ReplanReason::kPhaseChange);
  CHECK(s->phase == Phase::kDescent);
  CHECK(s->t_apply_ns == f.t0 + SecondsToNs(20.0));
  CHECK(s->problem.r0_I_m.isApprox(Vec3(50, 0, 0)));  // the ascent plan's end point
  CHECK(s->problem.rf_I_m.isApprox(Vec3(4.0, -100, 50)));  // over the landing pad
  CHECK(s->problem.vf_I_mps.isApprox(Vec3(-0.5, 0, 0)));
  CHECK(s->problem.glide_apex_I_m.isApprox(Vec3(0, -100, 50)));
  CHECK(s->problem.enable_glide_slope);
  CHECK(s->problem.mass_kg == Approx(60.0 - 0.1 * 19.5 - 0.1 * 0.5));
  // While that request is outstanding nothing else is asked for.
  auto in = f.At(19.6);
  in.request_outstanding = true;
  CHECK_FALSE(f.tm.Update(in).has_value());
}

TEST_CASE("Tracking error beyond the threshold replans to the same target from the predicted state",
          "[mvm][target_manager]") {
  Flying f(ThreePadParams());
  // Within the threshold (3 m, 2 m/s): no replan.
  CHECK_FALSE(f.tm.Update(f.At(5.0, Vec3(0, 2.9, 0), Vec3(0, 1.9, 0))).has_value());
  // Too soon after the plan started (min_interval 2 s): no replan even with a large error.
  CHECK_FALSE(f.tm.Update(f.At(1.0, Vec3(0, 4, 0))).has_value());
  const auto s = f.tm.Update(f.At(5.0, Vec3(0, 4, 0), Vec3(0, 1, 0)));
  REQUIRE(s.has_value());
  CHECK(s->reason == ReplanReason::kTrackingError);
  CHECK(s->phase == Phase::kAscent);
  CHECK(s->t_apply_ns == f.t0 + SecondsToNs(5.5));
  // Analytic prediction: plan at 5.5 s = [21, 0, 0], plus 4 m east and 1 m/s east for 0.5 s.
  CHECK(s->problem.r0_I_m.isApprox(Vec3(21.0, 4.5, 0.0)));
  CHECK(s->problem.v0_I_mps.isApprox(Vec3(2.0, 1.0, 0.0)));
  CHECK(s->problem.rf_I_m.isApprox(Vec3(100, -50, 25)));  // same target
  // A velocity error alone also triggers.
  CHECK(f.tm.Update(f.At(6.0, Vec3::Zero(), Vec3(0, 0, -2.5))).has_value());
  // Close to the plan's end (min_remaining 3 s) it does not.
  CHECK_FALSE(f.tm.Update(f.At(17.5, Vec3(0, 5, 0))).has_value());
}

TEST_CASE("A propulsion fault (changed engine ranges in the frame) replans with the new limits",
          "[mvm][target_manager]") {
  Flying f(ThreePadParams());
  auto in = f.At(8.0);
  in.limits = gnc::EngineLimits{130.0, 895.0, 30.0 * kDegToRad};  // 0.6 %: not a fault
  CHECK_FALSE(f.tm.Update(in).has_value());
  in.limits = gnc::EngineLimits{300.0, 700.0, 10.0 * kDegToRad};
  const auto s = f.tm.Update(in);
  REQUIRE(s.has_value());
  CHECK(s->reason == ReplanReason::kPropulsionFault);
  CHECK(s->problem.thrust_min_N == 300.0);
  CHECK(s->problem.thrust_max_N == 700.0);
  CHECK(s->limits.vane_max_rad == Approx(10.0 * kDegToRad));
  // Once a plan with the new limits is flown, the same limits are no fault.
  f.tm.OnPlanApplied(*s, ResultOf(f.plan), in.t_ns);
  in.t_ns += SecondsToNs(0.5);
  CHECK_FALSE(f.tm.Update(in).has_value());
  // A vane-only change is a fault too.
  in.limits.vane_max_rad = 20.0 * kDegToRad;
  CHECK(f.tm.Update(in).has_value());
}

TEST_CASE("Retarget: in descent a new plan to the new pad; in ascent the descent uses the new pad",
          "[mvm][target_manager]") {
  fsw::FlightSwParams p = ThreePadParams();
  p.targets.retargets = {{SecondsToNs(15.0), 2}};
  SECTION("descent") {
    Flying f(p, Phase::kDescent);
    CHECK_FALSE(f.tm.Update(f.At(4.0)).has_value());  // t = 14 s
    const auto s = f.tm.Update(f.At(5.0));            // t = 15 s
    REQUIRE(s.has_value());
    CHECK(s->reason == ReplanReason::kRetarget);
    CHECK(s->problem.rf_I_m.isApprox(Vec3(4.0, -40, -40)));
    CHECK(s->problem.glide_apex_I_m.isApprox(Vec3(0, -40, -40)));
    CHECK(f.tm.LandingPadIndex() == 2);
    CHECK_FALSE(f.tm.Update(f.At(5.1)).has_value());  // consumed once
  }
  SECTION("descent, while another request is outstanding: the retarget replan waits for it") {
    Flying f(p, Phase::kDescent);
    auto in = f.At(5.0);
    in.request_outstanding = true;
    CHECK_FALSE(f.tm.Update(in).has_value());
    CHECK(f.tm.LandingPadIndex() == 2);
    const auto s = f.tm.Update(f.At(5.2));
    REQUIRE(s.has_value());
    CHECK(s->reason == ReplanReason::kRetarget);
  }
  SECTION("ascent, while the phase-change plan (to the old pad) is being solved: replanned once applied") {
    // Campaign RTG-robust-single-0046: retarget 0.26 s after the phase-change request; the descent
    // plan flew to the old pad and landing guidance began 172 m from the new one (no touchdown in 180 s).
    fsw::FlightSwParams q = ThreePadParams();
    q.targets.retargets = {{SecondsToNs(29.6), 2}};
    Flying f(q, Phase::kAscent);
    const auto pc = f.tm.Update(f.At(19.5));
    REQUIRE(pc.has_value());
    REQUIRE(pc->reason == ReplanReason::kPhaseChange);
    CHECK(pc->problem.rf_I_m.isApprox(Vec3(4.0, -100, 50)));  // the old pad
    auto in = f.At(19.6);
    in.request_outstanding = true;
    CHECK_FALSE(f.tm.Update(in).has_value());
    CHECK(f.tm.LandingPadIndex() == 2);
    (void)f.tm.OnPlanApplied(*pc, ResultOf(f.plan), pc->t_apply_ns);
    const auto s = f.tm.Update(f.At(20.1));
    REQUIRE(s.has_value());
    CHECK(s->reason == ReplanReason::kRetarget);
    CHECK(s->problem.rf_I_m.isApprox(Vec3(4.0, -40, -40)));
  }
  SECTION("ascent") {
    Flying f(p, Phase::kAscent);
    CHECK_FALSE(f.tm.Update(f.At(5.0)).has_value());
    CHECK(f.tm.LandingPadIndex() == 2);
    const auto s = f.tm.Update(f.At(19.5));
    REQUIRE(s.has_value());
    CHECK(s->reason == ReplanReason::kPhaseChange);
    CHECK(s->problem.rf_I_m.isApprox(Vec3(4.0, -40, -40)));
  }
}

TEST_CASE("A fuel-starved descent plan (min landing error) marks the pad unreachable",
          "[mvm][target_manager]") {
  Flying f(ThreePadParams(), Phase::kDescent);
  CHECK(f.tm.PadReachable());
  PlanSpec s;
  s.reason = ReplanReason::kTrackingError;
  s.phase = Phase::kDescent;
  s.limits = kNominal;
  CHECK(f.tm.OnPlanApplied(s, ResultOf(f.plan, guidance::ProblemKind::kMinLandingError, 3.27), f.t0) ==
        PadStatus::kUnreachable);
  CHECK_FALSE(f.tm.PadReachable());
  CHECK(f.tm.CommittedMinError());
  CHECK(f.tm.OnPlanApplied(s, ResultOf(f.plan, guidance::ProblemKind::kMinFuel), f.t0) ==
        PadStatus::kReached);
  CHECK(f.tm.PadReachable());
  CHECK_FALSE(f.tm.CommittedMinError());
}

// Defect 2: a min-error plan that reaches the pad (the min-fuel problem failed on the glide cone) was
// called unreachable, landing guidance stopped holding the pad and the vehicle landed metres off.
TEST_CASE("A min-error descent plan that reaches the pad keeps it reachable", "[mvm][target_manager]") {
  Flying f(ThreePadParams(), Phase::kDescent);
  PlanSpec s;
  s.reason = ReplanReason::kRetarget;
  s.phase = Phase::kDescent;
  s.limits = kNominal;
  const auto kMinError = guidance::ProblemKind::kMinLandingError;
  CHECK(f.tm.OnPlanApplied(s, ResultOf(f.plan, kMinError, 0.0), f.t0) == PadStatus::kReached);
  CHECK(f.tm.PadReachable());
  // The edge, binary-exact: below the tolerance reaches, at it does not.
  CHECK(f.tm.OnPlanApplied(s, ResultOf(f.plan, kMinError, std::nextafter(kPadReachedTol_m, 0.0)),
                           f.t0) == PadStatus::kReached);
  CHECK(f.tm.OnPlanApplied(s, ResultOf(f.plan, kMinError, kPadReachedTol_m), f.t0) ==
        PadStatus::kUnreachable);
  CHECK_FALSE(f.tm.PadReachable());
  // An ascent plan says nothing of the pad.
  s.phase = Phase::kAscent;
  CHECK(f.tm.OnPlanApplied(s, ResultOf(f.plan, kMinError, 50.0), f.t0) == PadStatus::kNotDescent);
}

TEST_CASE("A min-error descent is not replanned for tracking errors (fuel committed)",
          "[mvm][target_manager]") {
  Flying f(ThreePadParams(), Phase::kDescent);
  PlanSpec s;
  s.reason = ReplanReason::kPhaseChange;
  s.phase = Phase::kDescent;
  s.limits = kNominal;
  (void)f.tm.OnPlanApplied(s, ResultOf(f.plan, guidance::ProblemKind::kMinLandingError, 3.0), f.t0);
  CHECK_FALSE(f.tm.Update(f.At(5.0, Vec3(0, 10, 0))).has_value());
  // A min-fuel plan with the same deviation is replanned.
  (void)f.tm.OnPlanApplied(s, ResultOf(f.plan), f.t0);
  const auto r = f.tm.Update(f.At(5.0, Vec3(0, 10, 0)));
  REQUIRE(r.has_value());
  CHECK(r->reason == ReplanReason::kTrackingError);
}

// Defect 4: retargets while landing guidance was active were never looked at.
TEST_CASE("Retargets in landing guidance: accepted as a divert when feasible, else rejected with a reason",
          "[mvm][target_manager]") {
  fsw::FlightSwParams p = ThreePadParams();
  // Pads (Up, East, North): 0 takeoff [0,0,0], 1 landing [0,-100,50], 2 [0,-40,-40], 3 [0,30,0].
  p.targets.retargets = {{20 * kNsPerSecond, 3}, {21 * kNsPerSecond, 1}, {22 * kNsPerSecond, 2}};
  p.landing.divert_max_distance_m = 30.0;
  p.landing.divert_min_height_m = 1.0;
  TargetManager tm(DtvVehicle(), p);
  const double m = DtvVehicle().mass.mass_wet_kg;
  CHECK_FALSE(tm.UpdateLanding(19 * kNsPerSecond, Vec3(3, 10, 0), m).has_value());
  // 20 m from pad 3 at 3 m: accepted, divert.
  auto d = tm.UpdateLanding(20 * kNsPerSecond, Vec3(3, 10, 0), m);
  REQUIRE(d.has_value());
  CHECK(d->accepted);
  CHECK(std::string(d->reason) == "divert");
  CHECK(d->distance_m == 20.0);
  CHECK(tm.LandingPadIndex() == 3);
  CHECK(tm.Diverting());
  CHECK_FALSE(tm.UpdateDivert(Vec3(3, 29.4, 0)));  // 0.6 m away: still diverting
  CHECK(tm.UpdateDivert(Vec3(3, 29.6, 0)));        // 0.4 m: done, once
  CHECK_FALSE(tm.Diverting());
  // Pad 1 is 111.8 m away: too far.
  d = tm.UpdateLanding(21 * kNsPerSecond, Vec3(3, 30, 0), m);
  REQUIRE(d.has_value());
  CHECK_FALSE(d->accepted);
  CHECK(std::string(d->reason) == "too_far");
  CHECK(tm.LandingPadIndex() == 3);
  // At 1 m (the minimum height) the divert is refused.
  d = tm.UpdateLanding(22 * kNsPerSecond, Vec3(1.0, -30, -30), m);
  REQUIRE(d.has_value());
  CHECK(std::string(d->reason) == "too_low");
  CHECK(tm.LandingPadIndex() == 3);
}

TEST_CASE("Landing divert: a retarget no farther than the divert being flown is accepted beyond 30 m",
          "[mvm][target_manager]") {
  // Campaign row RTG-fault-single-0105: landing guidance began 111 m short of its pad (a T/W 1.08
  // vehicle could not follow its plan) and diverted there; 76 m from it, the retarget to a pad 59 m
  // away was rejected as too far, and the vehicle taxied on to the farther pad.
  fsw::FlightSwParams p = ThreePadParams();
  // Pads (Up, East, North): 0 takeoff [0,0,0], 1 landing [0,-100,50], 2 [0,-40,-40], 3 [0,30,0].
  p.targets.retargets = {{20 * kNsPerSecond, 2}, {21 * kNsPerSecond, 3}};
  p.landing.divert_max_distance_m = 30.0;
  TargetManager tm(DtvVehicle(), p);
  const double m = DtvVehicle().mass.mass_wet_kg;
  const Vec3 r(4, -40, 20);  // 67.1 m from pad 1 (diverting), 60 m from pad 2, 72.8 m from pad 3
  tm.BeginLanding(r);
  REQUIRE(tm.Diverting());
  auto d = tm.UpdateLanding(20 * kNsPerSecond, r, m);
  REQUIRE(d.has_value());
  CHECK(d->accepted);
  CHECK(d->distance_m == Approx(60.0));
  CHECK(tm.LandingPadIndex() == 2);
  // Now diverting 60 m to pad 2: pad 3 (72.8 m) is farther than that, and beyond 30 m.
  d = tm.UpdateLanding(21 * kNsPerSecond, r, m);
  REQUIRE(d.has_value());
  CHECK_FALSE(d->accepted);
  CHECK(std::string(d->reason) == "too_far");
  CHECK(tm.LandingPadIndex() == 2);
}

TEST_CASE("Landing divert: refused without the fuel, or after a declaration", "[mvm][target_manager]") {
  fsw::FlightSwParams p = ThreePadParams();
  p.targets.retargets = {{20 * kNsPerSecond, 3}, {21 * kNsPerSecond, 2}};
  TargetManager tm(DtvVehicle(), p);
  const double dry = DtvVehicle().mass.mass_dry_kg;
  // 20 m at 1.5 m/s + 2 s + 3 m at 0.5 m/s = 21.3 s at hover: 1.5 alpha m g t = 0.65 kg; 0.1 kg left.
  auto d = tm.UpdateLanding(20 * kNsPerSecond, Vec3(3, 10, 0), dry + 0.1);
  REQUIRE(d.has_value());
  CHECK(std::string(d->reason) == "fuel");
  tm.DeclareInfeasible();
  d = tm.UpdateLanding(21 * kNsPerSecond, Vec3(3, -39, -39), DtvVehicle().mass.mass_wet_kg);
  REQUIRE(d.has_value());
  CHECK(std::string(d->reason) == "declared_infeasible");
  CHECK_FALSE(tm.PadReachable());
}

TEST_CASE("A retarget that falls due after a declaration, before landing guidance, is refused",
          "[mvm][target_manager]") {
  // The declaration (e.g. thrust below weight in the descent plan) comes at 14 s, the retarget to
  // pad 2 at 15 s, while optimal guidance still flies: the pad stays, no retarget plan is asked for.
  fsw::FlightSwParams p = ThreePadParams();
  p.targets.retargets = {{SecondsToNs(15.0), 2}};
  Flying f(p, Phase::kDescent);
  const int pad = f.tm.LandingPadIndex();
  REQUIRE(pad != 2);
  CHECK_FALSE(f.tm.Update(f.At(4.0)).has_value());  // t = 14 s
  f.tm.DeclareInfeasible();
  CHECK_FALSE(f.tm.Update(f.At(5.0)).has_value());  // t = 15 s: the retarget falls due
  CHECK(f.tm.LandingPadIndex() == pad);
  CHECK_FALSE(f.tm.PadReachable());  // lands where it is
  CHECK_FALSE(f.tm.Update(f.At(6.0)).has_value());
  // And once landing guidance begins, the retarget is not there to be taken again.
  CHECK_FALSE(f.tm.UpdateLanding(f.At(7.0).t_ns, f.At(7.0).r_I_m, 60.0).has_value());
  CHECK(f.tm.LandingPadIndex() == pad);
}

TEST_CASE("Landing guidance that begins far from the pad diverts first", "[mvm][target_manager]") {
  TargetManager tm(DtvVehicle(), ThreePadParams());
  tm.BeginLanding(tm.LandingPad_I_m() + Vec3(4, 1.0, 1.0));  // 1.41 m: lands directly
  CHECK_FALSE(tm.Diverting());
  tm.BeginLanding(tm.LandingPad_I_m() + Vec3(4, 3.0, 0.0));
  CHECK(tm.Diverting());
}

TEST_CASE("Emergency landing picks the horizontally closest abort pad and stops replanning",
          "[mvm][target_manager]") {
  Flying f(ThreePadParams());
  // Abort pads 0 [0,0], 2 [-40,-40], 3 [30,0] (East, North). Brute-force distances by hand:
  // at [*, 20, 0]: 20, 72.1, 10 -> pad 3; at [*, -30, -25]: 39.1, 18.0, 66.7 -> pad 2;
  // at [*, -100, 50] (over the landing pad, not an abort pad): 111.8, 108.2, 141.4 -> pad 2.
  CHECK(f.tm.ClosestAbortPad(Vec3(80, 20, 0)) == 3);
  CHECK(f.tm.ClosestAbortPad(Vec3(5, -30, -25)) == 2);
  CHECK(f.tm.ClosestAbortPad(Vec3(50, -100, 50)) == 2);
  CHECK(f.tm.ClosestAbortPad(Vec3(300, 1, 1)) == 0);  // altitude does not count
  CHECK(f.tm.BeginEmergency(Vec3(80, 20, 0)) == 3);
  CHECK(f.tm.Emergency());
  CHECK(f.tm.LandingPadIndex() == 3);
  CHECK(f.tm.LandingPad_I_m().isApprox(Vec3(0, 30, 0)));
  CHECK_FALSE(f.tm.Update(f.At(5.0, Vec3(0, 10, 0))).has_value());
  CHECK_FALSE(f.tm.Update(f.At(19.9)).has_value());
}

// Defect 7: thrust below weight / minimum thrust above weight were never named; the monitor reads the
// frame's ranges against the mass estimate. Hand-computed edges: m = 60 kg, g = 10 m/s^2, margins 5 %:
// T_max < 1.05 * 600 = 630 N is below weight; T_min * 1.05 > 600 N (T_min > 571.43 N) is above it.
TEST_CASE("Feasibility monitor: thrust below weight and minimum thrust above weight, confirmed",
          "[mvm][feasibility]") {
  fsw::MonitorParams p;
  p.hover_margin = 0.05;
  p.descent_margin = 0.05;
  p.confirm_s = 0.2;
  FeasibilityMonitor mon(p, 10.0);
  CHECK(mon.ThrustBelowWeight({130.0, std::nextafter(630.0, 0.0), 0.5}, 60.0));
  CHECK_FALSE(mon.ThrustBelowWeight({130.0, 630.0, 0.5}, 60.0));
  CHECK(mon.MinThrustAboveWeight({572.0, 900.0, 0.5}, 60.0));
  CHECK_FALSE(mon.MinThrustAboveWeight({571.0, 900.0, 0.5}, 60.0));

  MonitorInput in;
  in.engine_running = true;
  in.mass_kg = 60.0;
  in.limits = {130.0, 900.0, 0.5};
  for (int k = 0; k < 100; ++k) {
    in.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    CHECK(mon.Update(in) == Declared::kNone);
  }
  // T_max drops to 600 N at 1.0 s: declared once, 0.2 s later.
  in.limits.thrust_max_N = 600.0;
  Declared got = Declared::kNone;
  TimeNs t_declared = 0;
  for (int k = 100; k < 200; ++k) {
    in.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    const Declared d = mon.Update(in);
    if (d != Declared::kNone) {
      CHECK(got == Declared::kNone);  // once
      got = d;
      t_declared = in.t_ns;
    }
  }
  CHECK(got == Declared::kThrustBelowWeight);
  CHECK(t_declared == 1200 * kNsPerMs);
  CHECK(std::string(DeclaredName(got)) == "thrust_below_weight");
}

TEST_CASE("Feasibility monitor: no judgement without a running engine; a blip is not declared",
          "[mvm][feasibility]") {
  FeasibilityMonitor mon(fsw::MonitorParams{}, 9.80665);
  MonitorInput in;
  in.mass_kg = 61.6;
  in.limits = {700.0, 900.0, 0.5};  // min thrust above weight ...
  in.engine_running = false;        // ... but the engine is still starting
  for (int k = 0; k < 100; ++k) {
    in.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    CHECK(mon.Update(in) == Declared::kNone);
  }
  in.engine_running = true;
  in.t_ns = 2 * kNsPerSecond;
  CHECK(mon.Update(in) == Declared::kNone);  // 0.1 s of it, then gone
  in.t_ns += 100 * kNsPerMs;
  in.limits = {130.0, 900.0, 0.5};
  CHECK(mon.Update(in) == Declared::kNone);
  in.limits = {700.0, 900.0, 0.5};
  in.t_ns += 10 * kNsPerMs;
  CHECK(mon.Update(in) == Declared::kNone);
  in.t_ns += 200 * kNsPerMs;
  CHECK(mon.Update(in) == Declared::kMinThrustAboveWeight);
}

// Defect 8 (fuel_short): the reserve is the fuel of a vertical landing from here. Binary-exact model
// (hand-computed): alpha = 2^-14 s/m, m = 64 kg, g = 8 m/s^2 -> hover burn alpha m g = 1/32 kg/s;
// from 20 m: (20 - 4) m / 2 m/s + 4 m / 0.5 m/s = 8 s + 8 s = 16 s -> 0.5 kg; factor 1.5 -> 0.75 kg.
// Dry mass 63.25 kg: the fuel left (0.75 kg) is exactly the reserve at 20 m (not short: strict <).
// Climbing at 6 m/s from 17 m: idle deceleration g - T_min / m = 8 - 128 / 64 = 6 m/s^2, coast
// 36 / 12 = 3 m -> the same 20 m.
namespace {
LandingFuelModel ExactFuelModel() {
  LandingFuelModel m;
  m.mass_dry_kg = 63.25;
  m.alpha_s_per_m = std::ldexp(1.0, -14);
  m.thrust_min_N = 128.0;
  m.gravity_mps2 = 8.0;
  m.fast_descent_rate_mps = 2.0;
  m.slow_below_m = 4.0;
  m.slow_descent_rate_mps = 0.5;
  return m;
}
fsw::MonitorParams FuelMonitorParams() {
  fsw::MonitorParams p;
  p.confirm_s = 0.2;
  p.fuel_reserve_factor = 1.5;
  return p;
}
}  // namespace

TEST_CASE("Vertical landing fuel: hand-computed values (fast and slow segments, climb coast)",
          "[mvm][feasibility][fuel]") {
  const LandingFuelModel m = ExactFuelModel();
  CHECK(VerticalLandingFuel_kg(m, 64.0, 20.0, 0.0) == 0.5);
  CHECK(VerticalLandingFuel_kg(m, 64.0, 17.0, 6.0) == 0.5);   // coasts 3 m up first
  CHECK(VerticalLandingFuel_kg(m, 64.0, 20.0, -3.0) == 0.5);  // descending: no coast
  CHECK(VerticalLandingFuel_kg(m, 64.0, 2.0, 0.0) == 0.125);  // slow segment only: 4 s
  CHECK(VerticalLandingFuel_kg(m, 64.0, -1.0, 0.0) == 0.0);   // below the ground: nothing
  // The DTV design model: 52.5 kg at 30 m, g = 9.80665: 4e-5 * 52.5 * 9.80665 * (26 / 2 + 8) s.
  LandingFuelModel dtv;
  dtv.mass_dry_kg = 52.0;
  dtv.alpha_s_per_m = 4.0e-5;
  dtv.thrust_min_N = 130.0;
  dtv.gravity_mps2 = 9.80665;
  CHECK(VerticalLandingFuel_kg(dtv, 52.5, 30.0, 0.0) == Approx(0.432473265).epsilon(1e-12));
}

TEST_CASE("Feasibility monitor: fuel_short edge (fuel left against 1.5 x the vertical landing fuel)",
          "[mvm][feasibility][fuel]") {
  const FeasibilityMonitor mon(FuelMonitorParams(), 8.0, ExactFuelModel());
  MonitorInput in;
  in.engine_running = true;
  in.limits = {128.0, 900.0, 0.5};
  in.mass_kg = 64.0;
  in.in_flight = true;
  in.height_m = 20.0;
  CHECK(mon.Reserve_kg(in) == 0.75);
  CHECK_FALSE(mon.FuelShort(in));                 // fuel left == reserve
  in.mass_kg = std::nextafter(64.0, 0.0);         // one ulp lighter: less fuel than the reserve
  CHECK(mon.FuelShort(in));
  in.mass_kg = 64.0;
  in.height_m = 20.0 + std::ldexp(1.0, -20);      // 1 um higher (exact): the reserve exceeds the fuel
  CHECK(mon.Reserve_kg(in) > 0.75);
  CHECK(mon.FuelShort(in));
  in.height_m = 17.0;                             // 3 m lower, but climbing at 6 m/s: the same edge
  in.v_up_mps = 6.0;
  CHECK(mon.Reserve_kg(in) == 0.75);
  CHECK_FALSE(mon.FuelShort(in));
  in.v_up_mps = 6.01;
  CHECK(mon.FuelShort(in));
  in.in_flight = false;                           // on the ground: never fuel_short
  CHECK_FALSE(mon.FuelShort(in));
  // Without a fuel model (thrust checks only) nothing is raised.
  const FeasibilityMonitor thrust_only(FuelMonitorParams(), 8.0);
  in.in_flight = true;
  CHECK_FALSE(thrust_only.FuelShort(in));
}

TEST_CASE("Feasibility monitor: fuel_short declared once, confirm_s after the reserve is crossed",
          "[mvm][feasibility][fuel]") {
  FeasibilityMonitor mon(FuelMonitorParams(), 8.0, ExactFuelModel());
  MonitorInput in;
  in.engine_running = true;
  in.limits = {128.0, 900.0, 0.5};
  in.mass_kg = 64.0;  // 0.75 kg left
  in.in_flight = true;
  // A climb at 1 m/s (no coast counted below: v_up 0 keeps the arithmetic plain) from 10 m; the
  // reserve 1.5 x (h - 4) / 2 / 32 + 0.375 kg reaches 0.75 kg at 20 m, i.e. t = 10 s.
  Declared got = Declared::kNone;
  TimeNs t_declared = 0;
  int declarations = 0;
  for (int k = 0; k <= 1500; ++k) {
    in.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    in.height_m = 10.0 + 0.01 * k;
    // A one-period mass blip 1 s before the crossing is not declared (confirm_s).
    in.mass_kg = k == 900 ? 63.5 : 64.0;
    const Declared d = mon.Update(in);
    if (d != Declared::kNone) {
      ++declarations;
      got = d;
      t_declared = in.t_ns;
    }
  }
  CHECK(declarations == 1);
  CHECK(got == Declared::kFuelShort);
  // First short at k = 1001 (h = 20.01 m; 20.00 is the edge, not short), confirmed 0.2 s later.
  CHECK(t_declared == TimeNs{1001 + 20} * 10 * kNsPerMs);
  CHECK(std::string(DeclaredName(got)) == "fuel_short");
}

TEST_CASE("A descent target beyond 1.5 v_max tf_max is out of range (soft speed limit)", "[target_manager]") {
  // Seen: a pad 1500 m away with v_max 6 m/s, tf_max 90 s: the NLP met the soft speed limit with
  // eta ~ 25 m/s (plans at 30 m/s climbing to 500 m); the flight software chased them for 20 s.
  guidance::OptimalProblem p;
  p.v_max_mps = 6.0;
  p.tf_max_s = 90.0;  // range 1.5 * 6 * 90 = 810 m (binary-exact)
  p.r0_I_m = Vec3(50.0, 0.0, 0.0);
  p.rf_I_m = Vec3(4.0, 0.0, 810.0);
  CHECK_FALSE(mvm::BeyondRange(p));  // on the edge: in range
  p.rf_I_m = Vec3(4.0, 0.0, std::nextafter(810.0, 1e9));
  CHECK(mvm::BeyondRange(p));
  p.rf_I_m = Vec3(4.0, 486.0, 648.0);  // 810 m horizontal (3-4-5), altitude ignored
  CHECK_FALSE(mvm::BeyondRange(p));
  p.rf_I_m = Vec3(4.0, 486.0, 648.001);
  CHECK(mvm::BeyondRange(p));
  p.enable_max_speed = false;  // no speed limit: no range
  CHECK_FALSE(mvm::BeyondRange(p));
}

TEST_CASE("A replan after a fault starts from the thrust clamped into the new range", "[mvm][target_manager]") {
  // Node 0's thrust is fixed to the predicted spool state; after a fault narrowed the range it may
  // lie outside it (the engine clamps), and the problem was infeasible from its first row.
  const TargetManager tm(DtvVehicle(), ThreePadParams());
  const gnc::EngineLimits faulted{300.0, 700.0, 10.0 * kDegToRad};
  const Vec3 r0(40.0, 0.0, 0.0), v0(-2.0, 0.0, 0.0);
  const auto high = tm.BuildProblem(Phase::kDescent, r0, v0, Vec3(720.0, 0.0, 96.0), 60.0, faulted);
  CHECK(high.thrust0_I_N.norm() == Approx(700.0).epsilon(1e-12));
  CHECK(high.thrust0_I_N.normalized().isApprox(Vec3(720.0, 0.0, 96.0).normalized()));  // direction kept
  const auto low = tm.BuildProblem(Phase::kDescent, r0, v0, Vec3(200.0, 0.0, 0.0), 60.0, faulted);
  CHECK(low.thrust0_I_N.isApprox(Vec3(300.0, 0.0, 0.0)));
  const auto inside = tm.BuildProblem(Phase::kDescent, r0, v0, Vec3(500.0, 0.0, 0.0), 60.0, faulted);
  CHECK(inside.thrust0_I_N == Vec3(500.0, 0.0, 0.0));
}

TEST_CASE("Descent plans keep guidance.descent_thrust_reserve until a fault, if it leaves 1.1 m g",
          "[mvm][target_manager]") {
  fsw::FlightSwParams p = ThreePadParams();
  const VehicleParams v = DtvVehicle();
  const Vec3 r0(40.0, 0.0, 0.0), v0(-2.0, 0.0, 0.0), t0(600.0, 0.0, 0.0);
  const double g0 = p.control.gravity_mps2;
  {
    const TargetManager off(v, p);
    CHECK(off.BuildProblem(Phase::kDescent, r0, v0, t0, 60.0, kNominal).thrust_reserve_N == 0.0);
  }
  p.guidance.descent_thrust_reserve = 0.15;
  const TargetManager tm(v, p);
  const auto d = tm.BuildProblem(Phase::kDescent, r0, v0, t0, 60.0, kNominal);
  CHECK(d.thrust_reserve_N == Approx(0.15 * 900.0).epsilon(1e-12));
  CHECK(d.thrust_max_N == 900.0);  // the bound itself is the engine's: the solver applies the reserve
  CHECK(tm.BuildProblem(Phase::kAscent, r0, v0, t0, 60.0, kNominal).thrust_reserve_N == 0.0);
  const gnc::EngineLimits faulted{130.0, 780.0, 30.0 * kDegToRad};
  CHECK(tm.BuildProblem(Phase::kDescent, r0, v0, t0, 60.0, faulted).thrust_reserve_N == 0.0);
  // All or nothing: 900 N keeps 1.1 x 60 kg g / 0.95 = 681.3 N, so at most 218.7 N can be reserved.
  const double room_N = 900.0 - 1.1 * 60.0 * g0 / (1.0 - v.engine.nu_D);
  REQUIRE(room_N == Approx(218.7).margin(0.1));
  p.guidance.descent_thrust_reserve = 0.24;  // 216 N: kept
  CHECK(TargetManager(v, p).BuildProblem(Phase::kDescent, r0, v0, t0, 60.0, kNominal).thrust_reserve_N ==
        Approx(216.0).epsilon(1e-12));
  p.guidance.descent_thrust_reserve = 0.25;  // 225 N: not kept at all
  CHECK(TargetManager(v, p).BuildProblem(Phase::kDescent, r0, v0, t0, 60.0, kNominal).thrust_reserve_N == 0.0);
  // The triple (2700 N, 126 kg) keeps 0.4 x 2700 = 1080 N (room 2700 - 1.1 x 126 g / 0.95 = 1269 N).
  VehicleParams tri = v;
  tri.engine.thrust_min_N = 390.0;
  tri.engine.thrust_max_N = 2700.0;
  p.guidance.descent_thrust_reserve = 0.4;
  const gnc::EngineLimits tri_nominal{390.0, 2700.0, 30.0 * kDegToRad};
  CHECK(TargetManager(tri, p).BuildProblem(Phase::kDescent, r0, v0, Vec3(1240.0, 0.0, 0.0), 126.0,
                                           tri_nominal).thrust_reserve_N == Approx(1080.0).epsilon(1e-12));
}
