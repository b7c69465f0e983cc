#include "flight_sw/core/flight_software.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "flight_sw/test_support/alloc_counter.hpp"
#include "flight_sw/test_support/flight_sw_fixture.hpp"

using namespace fsvf;
using namespace fsvf::fsw;
using fsvf::test::CountAllocationsOnThisThread;
using fsvf::test::CountedAllocations;
using mvm::Mode;

namespace {

constexpr TimeNs kDt = 10 * kNsPerMs;
constexpr double kG = 9.80665;

// Synthetic "solver": a straight line from r0 to rf in tf_s with a smoothstep profile (zero
// acceleration at both ends), thrust = m (a - g), mass constant. Independent of the Ipopt library.
guidance::SolveResult LinePlan(const guidance::OptimalProblem& q, double tf_s,
                               guidance::SolveStatus status = guidance::SolveStatus::kSuccess,
                               guidance::ProblemKind kind = guidance::ProblemKind::kMinFuel) {
  guidance::SolveResult r;
  r.status = status;
  r.kind = kind;
  r.tf_s = tf_s;
  r.iterations = 12;
  r.solve_ms = 3.5;
  const Vec3 d = q.rf_I_m - q.r0_I_m;
  for (int i = 0; i <= 40; ++i) {
    const double s = i / 40.0;
    guidance::TrajectoryPoint p;
    p.t_s = s * tf_s;
    p.r_I_m = q.r0_I_m + d * (3 * s * s - 2 * s * s * s);
    p.v_I_mps = d * (6 * s - 6 * s * s) / tf_s;
    const Vec3 a = d * (6 - 12 * s) / (tf_s * tf_s);
    p.mass_kg = q.mass_kg;
    p.thrust_I_N = q.mass_kg * (a - Vec3(-kG, 0, 0));
    r.trajectory.points.push_back(p);
  }
  return r;
}

// The flight software on the kinematic vehicle of the fixtures (the MVM logic is under test here,
// not the control loop), engine start sequence of 3 s; plans from LinePlan.
struct Harness {
  FlightSoftware fsw;
  fsw::test::KinematicVehicle vehicle;
  msg::SensorFrame& f = vehicle.Frame();
  std::vector<std::int8_t> modes;
  double plan_tf_s = 10.0;
  bool fail_all = false;
  bool solve = true;
  std::vector<msg::ActuatorCommand> cmds;

  explicit Harness(const FlightSwParams& p) : fsw(fsw::test::DtvVehicle(), p) { cmds.reserve(20000); }

  void SolvePending() {
    while (fsw.WaitingForPlanAt(f.t_ns) || solve) {
      auto req = fsw.TakePlanRequest();
      if (!req) break;
      guidance::PlanResult res;
      res.id = req->id;
      res.t_apply_ns = req->t_apply_ns;
      res.result = LinePlan(req->problem, plan_tf_s,
                            fail_all ? guidance::SolveStatus::kInfeasible
                                     : guidance::SolveStatus::kSuccess);
      fsw.OfferPlanResult(std::move(res));
    }
  }

  // One period: solve what is due (as the FES does), step with allocation counting, move the vehicle.
  msg::ActuatorCommand Tick() {
    SolvePending();
    CountAllocationsOnThisThread(true);
    const msg::ActuatorCommand c = fsw.Step(f);
    CountAllocationsOnThisThread(false);
    cmds.push_back(c);
    const FlightLogRow& log = fsw.LastLog();
    if (modes.empty() || modes.back() != log.mode) modes.push_back(log.mode);
    vehicle.Advance(c, log);
    return c;
  }

  void RunUntil(double t_s) {
    while (f.t_ns < SecondsToNs(t_s)) (void)Tick();
  }

  [[nodiscard]] std::vector<MvmEvent> EventsOf(MvmEventKind k) const {
    std::vector<MvmEvent> out;
    for (const MvmEvent& e : fsw.Events()) {
      if (e.kind == k) out.push_back(e);
    }
    return out;
  }
};

}  // namespace

TEST_CASE("FlightSoftware flies the nominal mode sequence on a scripted sensor sequence",
          "[flight_software]") {
  Harness h(fsw::test::ThreePadParams());
  h.solve = false;  // solve only what is due, like the FES
  const std::uint64_t allocs0 = CountedAllocations();

  h.RunUntil(0.995);
  CHECK(h.fsw.Mode() == Mode::kEngineOff);
  (void)h.Tick();  // t = 1.0 s: start command
  CHECK(h.fsw.Mode() == Mode::kEngineStartup);
  CHECK(h.cmds.back().engine == msg::EngineRequest::kStart);
  CHECK(h.cmds.back().thrust_cmd_N == 130.0);  // idle
  // The first plan is asked for at once, due when the engine reaches idle (1 s + 3 s).
  REQUIRE_FALSE(h.EventsOf(MvmEventKind::kPlanRequested).empty());
  CHECK(h.EventsOf(MvmEventKind::kPlanRequested)[0].t_apply_ns == 4 * kNsPerSecond);
  CHECK_FALSE(h.fsw.WaitingForPlanAt(SecondsToNs(3.99)));
  CHECK(h.fsw.WaitingForPlanAt(4 * kNsPerSecond));

  h.RunUntil(4.0);
  CHECK(h.fsw.Mode() == Mode::kEngineStartup);
  (void)h.Tick();  // t = 4.0: plan applied, engine running -> takeoff
  CHECK(h.fsw.Mode() == Mode::kTakeoff);
  REQUIRE(h.EventsOf(MvmEventKind::kPlanApplied).size() == 1);
  CHECK(h.EventsOf(MvmEventKind::kPlanApplied)[0].t_ns == 4 * kNsPerSecond);

  // Takeoff at 3 m/s to 4.5 m: about 1.5 s.
  h.RunUntil(5.4);
  CHECK(h.fsw.Mode() == Mode::kTakeoff);
  CHECK(h.fsw.LastLog().v_ref_I_mps.x() == Approx(3.0));
  CHECK(h.fsw.LastLog().v_ref_I_mps.tail<2>().norm() == 0.0);
  h.RunUntil(5.7);
  REQUIRE(h.fsw.Mode() == Mode::kOptimal);
  const TimeNs t0 = h.fsw.ActivePlanStart();
  CHECK(t0 >= SecondsToNs(5.4));
  CHECK(t0 <= SecondsToNs(5.6));

  // Optimal guidance: the reference is the plan resampled at the G&C rate; a = T/m + g.
  h.RunUntil(NsToSeconds(t0) + 3.0);
  {
    const FlightLogRow& log = h.fsw.LastLog();
    const double tp = NsToSeconds(log.t_ns - t0);
    const guidance::TrajectoryPoint p = guidance::Sample(h.fsw.ActivePlan(), tp);
    CHECK(log.plan_time_s == Approx(tp));
    CHECK((log.r_ref_I_m - p.r_I_m).norm() < 1e-9);
    const Vec3 a = p.thrust_I_N / p.mass_kg + Vec3(-kG, 0, 0);
    CHECK((log.a_ref_I_mps2 - a).norm() < 1e-9);
    // Independent check against the analytic smoothstep line: from [4.5,0,0] towards [100,-50,25].
    const double s = tp / 10.0;
    const Vec3 r_exact =
        Vec3(4.5, 0, 0) + (Vec3(100, -50, 25) - Vec3(4.5, 0, 0)) * (3 * s * s - 2 * s * s * s);
    CHECK((log.r_ref_I_m - r_exact).norm() < 0.05);  // 40 linear segments
  }

  // Phase change: the descent plan is requested lead (0.5 s) before the ascent plan ends and
  // switched in exactly at its end.
  const TimeNs t_end = t0 + 10 * kNsPerSecond;
  h.RunUntil(NsToSeconds(t_end) - 0.01);
  const auto reqs = h.EventsOf(MvmEventKind::kPlanRequested);
  REQUIRE(reqs.size() == 2);
  CHECK(std::string(reqs[1].what) == "phase_change");
  CHECK(reqs[1].t_apply_ns == t_end);
  CHECK(reqs[1].t_ns == t_end - 50 * kDt);
  const std::uint32_t ascent_id = h.fsw.LastLog().active_plan_id;
  (void)h.Tick();  // t_end - 0.01
  CHECK(h.fsw.LastLog().active_plan_id == ascent_id);
  (void)h.Tick();  // t_end
  CHECK(h.fsw.LastLog().active_plan_id == reqs[1].plan_id);
  CHECK(h.fsw.ActivePlanStart() == t_end);
  CHECK(h.fsw.Targets().CurrentPhase() == mvm::Phase::kDescent);

  // Descent ends 4 m over the landing pad -> landing guidance -> touchdown -> idle -> shutdown.
  h.RunUntil(NsToSeconds(t_end) + 10.05);
  CHECK(h.fsw.Mode() == Mode::kLanding);
  CHECK(h.fsw.LastLog().v_ref_I_mps.x() == Approx(-0.5));
  h.RunUntil(NsToSeconds(t_end) + 10.0 + 8.5);
  CHECK(h.fsw.Mode() == Mode::kIdle);
  CHECK(h.cmds.back().thrust_cmd_N == 130.0);
  h.RunUntil(NsToSeconds(t_end) + 10.0 + 8.5 + 5.1);
  CHECK(h.fsw.Mode() == Mode::kEngineOff);
  CHECK(h.cmds.back().engine == msg::EngineRequest::kShutdown);
  CHECK(h.cmds.back().thrust_cmd_N == 0.0);

  CHECK(h.modes == std::vector<std::int8_t>{-1, 0, 1, 2, 3, 4, -1});
  // Every transition is an event, in order.
  const auto tr = h.EventsOf(MvmEventKind::kTransition);
  REQUIRE(tr.size() == 6);
  for (std::size_t i = 0; i < tr.size(); ++i) {
    CHECK(tr[i].from_mode == h.modes[i]);
    CHECK(tr[i].to_mode == h.modes[i + 1]);
  }
  CHECK(std::string(tr[0].what) == "start_command");
  CHECK(std::string(tr[2].what) == "takeoff_altitude_reached");
  CHECK(std::string(tr[4].what) == "touchdown");
  // The commands echo the frames and carry the mode.
  CHECK(h.cmds[100].t_ns == SecondsToNs(1.0));
  CHECK(h.cmds[100].mode == 0);
  CHECK(h.fsw.Counters().plans_applied == 2);
  CHECK(h.fsw.Counters().plans_failed == 0);
  // No heap allocation in any Step() of the whole flight.
  CHECK(CountedAllocations() - allocs0 == 0);
}

TEST_CASE("No trajectory during warm-up: the vehicle goes to idle and never takes off",
          "[flight_software]") {
  Harness h(fsw::test::ThreePadParams());
  h.fail_all = true;
  h.RunUntil(25.0);
  CHECK(h.modes == std::vector<std::int8_t>{-1, 0, 4, -1});
  const auto tr = h.EventsOf(MvmEventKind::kTransition);
  REQUIRE(tr.size() == 3);
  CHECK(std::string(tr[1].what) == "startup_timeout");
  CHECK(tr[1].t_ns == SecondsToNs(1.0 + 10.0));
  // First plan + 3 retries, all failed.
  CHECK(h.EventsOf(MvmEventKind::kPlanRequested).size() == 4);
  CHECK(h.EventsOf(MvmEventKind::kPlanFailed).size() == 4);
  for (const msg::ActuatorCommand& c : h.cmds) {
    CHECK(c.thrust_cmd_N <= 130.0);
    CHECK(c.mode != 1);
  }
  CHECK(h.f.r_I_m[0] == 0.0);
}

TEST_CASE("A forced solver failure in optimal guidance lands at the closest abort pad",
          "[flight_software]") {
  FlightSwParams p = fsw::test::ThreePadParams();
  p.inject_solver_failure = true;
  p.inject_solver_failure_ns = SecondsToNs(9.0);
  Harness h(p);
  h.RunUntil(9.0);
  REQUIRE(h.fsw.Mode() == Mode::kOptimal);
  (void)h.Tick();  // t = 9.0 s
  CHECK(h.fsw.Mode() == Mode::kLanding);
  const Vec3 r(h.fsw.LastLog().r_I_m);
  // Brute force over the abort pads 0 [0,0], 2 [-40,-40], 3 [30,0] (East, North).
  const std::vector<std::pair<int, Vec3>> abort = {
      {0, Vec3(0, 0, 0)}, {2, Vec3(0, -40, -40)}, {3, Vec3(0, 30, 0)}};
  int best = -1;
  double best_d = 1e18;
  for (const auto& [i, pad] : abort) {
    const double d = std::hypot(pad.y() - r.y(), pad.z() - r.z());
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  CHECK(h.fsw.LastLog().landing_pad == best);
  REQUIRE_FALSE(h.EventsOf(MvmEventKind::kEmergency).empty());
  CHECK(h.EventsOf(MvmEventKind::kEmergency)[0].pad == best);
  const auto tr = h.EventsOf(MvmEventKind::kTransition);
  CHECK(std::string(tr.back().what) == "solver_failure");
  CHECK(std::string(tr.back().detail) == "emergency_landing");
  // Landing guidance holds the abort pad's East/North and no plan is requested any more.
  const std::size_t n_req = h.EventsOf(MvmEventKind::kPlanRequested).size();
  h.RunUntil(12.0);
  CHECK(h.fsw.LastLog().v_ref_I_mps.x() == Approx(-2.0));  // emergency descent rate while high
  CHECK(h.EventsOf(MvmEventKind::kPlanRequested).size() == n_req);
  CHECK(h.fsw.LastLog().r_ref_I_m.y() == Approx(abort[best == 0 ? 0 : best == 2 ? 1 : 2].second.y()));
}

TEST_CASE("A solve that comes back failed in optimal guidance also triggers the emergency landing",
          "[flight_software]") {
  Harness h(fsw::test::ThreePadParams());
  h.RunUntil(8.0);
  REQUIRE(h.fsw.Mode() == Mode::kOptimal);
  h.fail_all = true;
  // Push the vehicle 6 m East: a tracking-error replan is requested, and its solve fails.
  h.f.r_I_m[1] += 6.0;
  h.RunUntil(9.0);
  CHECK(h.fsw.Mode() == Mode::kLanding);
  const auto req = h.EventsOf(MvmEventKind::kPlanRequested);
  REQUIRE(req.size() == 2);
  CHECK(std::string(req[1].what) == "tracking_error");
  CHECK(h.EventsOf(MvmEventKind::kPlanFailed).size() == 1);
  CHECK(h.fsw.Targets().Emergency());
}

TEST_CASE("A result offered early is switched in exactly at its t_apply; a stale id is dropped",
          "[flight_software]") {
  Harness h(fsw::test::ThreePadParams());
  h.solve = true;  // solve as soon as asked (early)
  h.RunUntil(1.01);
  CHECK(h.fsw.Mode() == Mode::kEngineStartup);
  h.RunUntil(4.0);
  CHECK(h.EventsOf(MvmEventKind::kPlanApplied).empty());  // offered at 1 s, due at 4 s
  CHECK(h.fsw.LastLog().active_plan_id == 0);
  (void)h.Tick();
  CHECK(h.EventsOf(MvmEventKind::kPlanApplied).size() == 1);
  guidance::PlanResult stale;
  stale.id = 999;
  h.fsw.OfferPlanResult(std::move(stale));
  CHECK(h.fsw.Counters().plans_discarded == 1);
  CHECK(h.EventsOf(MvmEventKind::kPlanDiscarded).size() == 1);
}

TEST_CASE("Fuel-starved descent plan: landing guidance only nulls the lateral velocity",
          "[flight_software]") {
  Harness h(fsw::test::ThreePadParams());
  // Serve the descent plan as a minimum-landing-error solution.
  h.solve = false;
  h.RunUntil(15.0);
  REQUIRE(h.fsw.Mode() == Mode::kOptimal);
  while (!h.fsw.WaitingForPlanAt(h.f.t_ns)) (void)h.Tick();
  auto req = h.fsw.TakePlanRequest();
  REQUIRE(req.has_value());
  guidance::PlanResult res;
  res.id = req->id;
  res.t_apply_ns = req->t_apply_ns;
  res.result = LinePlan(req->problem, 10.0, guidance::SolveStatus::kSuccess,
                        guidance::ProblemKind::kMinLandingError);
  h.fsw.OfferPlanResult(std::move(res));
  (void)h.Tick();
  CHECK_FALSE(h.fsw.Targets().PadReachable());
  CHECK(h.fsw.LastLog().pad_reachable == 0);
  h.RunUntil(NsToSeconds(h.fsw.ActivePlanStart()) + 10.1);
  REQUIRE(h.fsw.Mode() == Mode::kLanding);
  // Displace the vehicle: the lateral reference follows it (no pull back to the pad).
  h.f.r_I_m[1] += 2.0;
  (void)h.Tick();
  CHECK(h.fsw.LastLog().r_ref_I_m.y() == Approx(h.fsw.LastLog().r_I_m.y()));
}

TEST_CASE("An engine failure during startup shuts down and is logged once", "[flight_software]") {
  Harness h(fsw::test::ThreePadParams());
  h.RunUntil(2.0);
  REQUIRE(h.fsw.Mode() == Mode::kEngineStartup);
  h.f.engine_state = msg::EngineState::kFailed;
  h.RunUntil(2.5);
  CHECK(h.fsw.Mode() == Mode::kEngineOff);
  CHECK(h.EventsOf(MvmEventKind::kEngineFailure).size() == 1);
  CHECK(std::string(h.EventsOf(MvmEventKind::kTransition).back().what) == "engine_failure");
}
