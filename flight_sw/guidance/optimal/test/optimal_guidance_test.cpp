// Tests of the optimal guidance against independent references: a fine re-integration of the plan's
// thrust profile (classical RK4 at 1 ms written here, not the solver's closed-form RK4 step), a much
// finer grid, an explicit reachability search, Ipopt's finite-difference derivative checker.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <dlfcn.h>

#include <catch2/catch.hpp>
#include <coin/IpUtils.hpp>

#include "flight_sw/guidance/optimal/ipopt_task_clock.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"
#include "common/config/config_node.hpp"
#include "flight_sw/guidance/optimal/tools/problem_yaml.hpp"

namespace {

using fsvf::Vec3;
using namespace fsvf::guidance;

// The example problems, with a generous deadline: CI machines are shared and wall time is not what
// these tests measure (the deadline test sets its own).
GuidanceCase Load(const std::string& name) {
  GuidanceCase c = LoadGuidanceCase(std::string(FSVF_SOURCE_DIR) + "/config/guidance/" + name + ".yaml");
  c.solver.deadline_s = 10.0;
  return c;
}

struct State {
  Vec3 r, v;
  double m;
};

// Thrust of the plan at t: linear between nodes (the plan's constant thrust rate), held after tf.
Vec3 PlanThrust(const Trajectory& tr, double t) {
  const auto& P = tr.points;
  if (t <= P.front().t_s) return P.front().thrust_I_N;
  for (std::size_t k = 1; k < P.size(); ++k) {
    if (t <= P[k].t_s) {
      const double w = (t - P[k - 1].t_s) / (P[k].t_s - P[k - 1].t_s);
      return (1.0 - w) * P[k - 1].thrust_I_N + w * P[k].thrust_I_N;
    }
  }
  return P.back().thrust_I_N;
}

State Deriv(const OptimalProblem& p, const State& s, const Vec3& T) {
  return {s.v, T / s.m + p.gravity_I_mps2, -p.alpha_s_per_m * T.norm()};
}

struct Margins {
  double max_pos_err_m = 0, max_vel_err_mps = 0, max_mass_err_kg = 0;  // vs plan nodes
  double min_thrust_margin_N = 1e300;   // |T| - T_min
  double min_upper_margin_N = 1e300;    // T_upper(h) - |T|
  double max_tilt_rad = 0;
  double min_glide_margin_m = 1e300;    // (r_up - apex_up) - tan(gs) |r_h - apex_h|
  double max_rate_Nps = 0;
  double max_speed_mps = 0;
  double min_mass_kg = 1e300;
  State final{};
};

// Independent re-integration with classical RK4 at dt (fine) and constraint checks at every step.
Margins Reintegrate(const OptimalProblem& p, const Trajectory& tr, double dt = 1e-3) {
  Margins g;
  State s{tr.points.front().r_I_m, tr.points.front().v_I_mps, tr.points.front().mass_kg};
  const double tf = tr.points.back().t_s;
  const int steps = static_cast<int>(std::ceil(tf / dt));
  const double h = tf / steps;
  std::size_t next_node = 1;
  const double tan_gs = std::tan(p.glide_slope_rad);
  auto check = [&](double t, const State& x) {
    const Vec3 T = PlanThrust(tr, t);
    g.min_thrust_margin_N = std::min(g.min_thrust_margin_N, T.norm() - p.thrust_min_N);
    const double upper = p.enable_altitude_thrust
                             ? (1 - p.nu_D) * p.thrust_max_N * (1 - p.beta_per_m * x.r[0])
                             : p.thrust_max_N;
    g.min_upper_margin_N = std::min(g.min_upper_margin_N, upper - T.norm());
    g.max_tilt_rad = std::max(g.max_tilt_rad, std::atan2(std::hypot(T[1], T[2]), T[0]));
    const Vec3 d = x.r - p.glide_apex_I_m;
    g.min_glide_margin_m = std::min(g.min_glide_margin_m, d[0] - tan_gs * std::hypot(d[1], d[2]));
    g.max_speed_mps = std::max(g.max_speed_mps, x.v.norm());
    g.min_mass_kg = std::min(g.min_mass_kg, x.m);
  };
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    check(t, s);
    auto add = [](const State& a, const State& k, double f) { return State{a.r + f * k.r, a.v + f * k.v, a.m + f * k.m}; };
    const State k1 = Deriv(p, s, PlanThrust(tr, t));
    const State k2 = Deriv(p, add(s, k1, 0.5 * h), PlanThrust(tr, t + 0.5 * h));
    const State k3 = Deriv(p, add(s, k2, 0.5 * h), PlanThrust(tr, t + 0.5 * h));
    const State k4 = Deriv(p, add(s, k3, h), PlanThrust(tr, t + h));
    s.r += h / 6 * (k1.r + 2 * k2.r + 2 * k3.r + k4.r);
    s.v += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    s.m += h / 6 * (k1.m + 2 * k2.m + 2 * k3.m + k4.m);
    const double t1 = (i + 1) * h;
    while (next_node < tr.points.size() && tr.points[next_node].t_s <= t1 + 0.5 * h) {
      // Node times are on the fine grid only approximately: compare within half a fine step of motion.
      const TrajectoryPoint& q = tr.points[next_node];
      g.max_pos_err_m = std::max(g.max_pos_err_m, (q.r_I_m - s.r).norm() - s.v.norm() * std::abs(q.t_s - t1));
      g.max_vel_err_mps = std::max(g.max_vel_err_mps, (q.v_I_mps - s.v).norm() - 20.0 * std::abs(q.t_s - t1));
      g.max_mass_err_kg = std::max(g.max_mass_err_kg, std::abs(q.mass_kg - s.m));
      ++next_node;
    }
  }
  check(tf, s);
  for (std::size_t k = 1; k < tr.points.size(); ++k) {
    const double dtk = tr.points[k].t_s - tr.points[k - 1].t_s;
    g.max_rate_Nps = std::max(g.max_rate_Nps, (tr.points[k].thrust_I_N - tr.points[k - 1].thrust_I_N).norm() / dtk);
  }
  g.final = s;
  return g;
}

// Every constraint on the re-integrated trajectory, with the tolerances stated here:
// states at nodes within 5 cm / 1 cm/s / max(1 g, 1e-4 fuel) of the plan; thrust ring and altitude-derated maximum within
// 0.5 % of T_max between nodes (the plan interpolates thrust linearly: chords of the ring); tilt within
// 0.3 deg; glide cone within 0.3 m; thrust rate exact; final state in the tolerance box + 5 cm, 1 cm/s.
void CheckPlan(const OptimalProblem& p, const SolveResult& r, bool min_error = false) {
  REQUIRE(IsFlyable(r.status));
  REQUIRE(r.trajectory.points.size() >= 3);
  const Margins g = Reintegrate(p, r.trajectory);
  CHECK(g.max_pos_err_m < 0.05);
  CHECK(g.max_vel_err_mps < 0.01);
  CHECK(g.max_mass_err_kg < std::max(1e-3, 1e-4 * r.fuel_kg));
  CHECK(g.min_thrust_margin_N > -0.005 * p.thrust_max_N);
  CHECK(g.min_upper_margin_N > -0.005 * p.thrust_max_N);
  if (p.enable_tilt) CHECK(g.max_tilt_rad < p.tilt_max_rad + 0.3 * fsvf::kDegToRad);
  if (p.enable_glide_slope && !min_error) {
    // The cone is imposed from node 1 on (node 0 is the given state).
    CHECK(g.min_glide_margin_m > -0.3);
  }
  if (p.enable_thrust_rate) CHECK(g.max_rate_Nps < p.thrust_rate_max_Nps * (1 + 1e-6));
  CHECK(g.min_mass_kg > p.mass_dry_kg - 1e-3);
  const Vec3 dr = g.final.r - p.rf_I_m;
  const Vec3 dv = g.final.v - p.vf_I_mps;
  CHECK(std::abs(dr[0]) < p.r_tol_m + 0.05);
  if (!min_error) {
    CHECK(std::abs(dr[1]) < p.r_tol_m + 0.05);
    CHECK(std::abs(dr[2]) < p.r_tol_m + 0.05);
  }
  for (int j = 0; j < 3; ++j) CHECK(std::abs(dv[j]) < p.v_tol_mps + 0.01);
  CHECK(r.fuel_kg == Approx(p.mass_kg - g.final.m).margin(1e-3));
  CHECK(r.max_violation < 1e-6);
}

}  // namespace

TEST_CASE("re-integrated DTV plans satisfy every constraint", "[optimal_guidance][reintegration]") {
  for (const char* name : {"dtv_ascent", "dtv_descent", "dtv_retarget", "dtv_engine_fault"}) {
    INFO(name);
    const GuidanceCase c = Load(name);
    OptimalGuidance g(c.solver);
    const SolveResult r = g.Solve(c.problem);
    CHECK(r.kind == ProblemKind::kMinFuel);
    CheckPlan(c.problem, r);
    CHECK(r.tf_s >= c.problem.tf_min_s);
    CHECK(r.tf_s <= c.problem.tf_max_s);
  }
}

TEST_CASE("the stage KKT solver and MUMPS give the same plans", "[optimal_guidance][kkt]") {
  for (const char* name : {"dtv_ascent", "dtv_descent", "dtv_retarget", "dtv_engine_fault", "dtv_fuel_short",
                           "mars_landing"}) {
    INFO(name);
    const GuidanceCase c = Load(name);
    SolverOptions so = c.solver;
    so.kkt_solver = KktSolver::kStage;
    SolverOptions sm = c.solver;
    sm.kkt_solver = KktSolver::kMumps;
    OptimalGuidance gs(so), gm(sm);
    const SolveResult rs = gs.Solve(c.problem);
    const SolveResult rm = gm.Solve(c.problem);
    REQUIRE(IsFlyable(rs.status));
    REQUIRE(IsFlyable(rm.status));
    CHECK(rs.kkt_fallbacks == 0);  // the stage layout described every system Ipopt built
    CHECK(rs.kind == rm.kind);
    CHECK(rs.fuel_kg == Approx(rm.fuel_kg).epsilon(1e-6));
    CHECK(rs.tf_s == Approx(rm.tf_s).epsilon(1e-5));
    CHECK(rs.landing_error_m == Approx(rm.landing_error_m).margin(1e-4));
  }
}

TEST_CASE("Ipopt's restoration phase runs on the stage KKT solver too", "[optimal_guidance][kkt]") {
  GuidanceCase c = Load("dtv_descent");
  c.solver.ipopt_options.emplace_back("start_with_resto", "yes");
  OptimalGuidance g(c.solver);
  const SolveResult r = g.Solve(c.problem);
  CHECK(r.restoration_phase);
  CHECK(r.kkt_fallbacks == 0);
  REQUIRE(IsFlyable(r.status));
  CheckPlan(c.problem, r);
}

TEST_CASE("a system the stage layout does not describe is solved again with MUMPS", "[optimal_guidance][kkt]") {
  // relax_bounds keeps the fixed initial state as variables: Ipopt's KKT system then has rows no
  // layout knows, the stage solver refuses it at analysis and the solve falls back.
  GuidanceCase c = Load("dtv_descent");
  c.solver.ipopt_options.emplace_back("fixed_variable_treatment", "relax_bounds");
  OptimalGuidance g(c.solver);
  const SolveResult r = g.Solve(c.problem);
  CHECK(r.kkt_fallbacks == 1);
  CHECK_THAT(r.message, Catch::Contains("stage KKT solver") && Catch::Contains("dimension"));
  REQUIRE(IsFlyable(r.status));
  CheckPlan(c.problem, r);
}

TEST_CASE("libipopt's task timing resolves to our monotonic clock, not getrusage", "[optimal_guidance][clock]") {
  // The dynamic linker binds libipopt's PLT calls to the first definition in search order: ours only if
  // this executable exports it (ipopt_task_clock.hpp).
  CHECK(dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv") == reinterpret_cast<void*>(&Ipopt::CpuTime));
  CHECK(dlsym(RTLD_DEFAULT, "_ZN5Ipopt7SysTimeEv") == reinterpret_cast<void*>(&Ipopt::SysTime));
  CHECK(IpoptTaskClockIsMonotonic());
}

TEST_CASE("the Mars powered-descent case (tonnes, kN) is solved and re-integrates", "[optimal_guidance][mars]") {
  const GuidanceCase c = Load("mars_landing");
  OptimalGuidance g(c.solver);
  const SolveResult r = g.Solve(c.problem);
  CHECK(r.kind == ProblemKind::kMinFuel);
  CheckPlan(c.problem, r);
  CHECK(r.iterations < 60);  // well scaled: comparable to the DTV cases
  CHECK(r.fuel_kg < c.problem.mass_kg - c.problem.mass_dry_kg);
}

TEST_CASE("fuel is within 1% of the same problem on a four times finer grid", "[optimal_guidance][optimality]") {
  for (const char* name : {"dtv_descent", "mars_landing"}) {
    INFO(name);
    GuidanceCase c = Load(name);
    SolverOptions coarse = c.solver;
    coarse.nodes = 30;
    SolverOptions fine = c.solver;
    fine.nodes = 120;
    fine.deadline_s = 20.0;
    fine.max_iterations = 1000;
    OptimalGuidance gc(coarse), gf(fine);
    const SolveResult rc = gc.Solve(c.problem);
    const SolveResult rf = gf.Solve(c.problem);
    REQUIRE(IsFlyable(rc.status));
    REQUIRE(IsFlyable(rf.status));
    CHECK(rc.fuel_kg == Approx(rf.fuel_kg).epsilon(0.01));
    CHECK(rc.tf_s == Approx(rf.tf_s).epsilon(0.05));
  }
}

TEST_CASE("a warm start from the shifted plan converges faster to the same plan", "[optimal_guidance][warm_start]") {
  const GuidanceCase c = Load("dtv_descent");
  OptimalGuidance g(c.solver);
  const SolveResult r0 = g.Solve(c.problem);
  REQUIRE(IsFlyable(r0.status));
  const double dt = 0.5;
  OptimalProblem p1 = c.problem;
  const TrajectoryPoint s = Sample(r0.trajectory, dt);
  p1.r0_I_m = s.r_I_m;
  p1.v0_I_mps = s.v_I_mps;
  p1.thrust0_I_N = s.thrust_I_N;
  p1.mass_kg = s.mass_kg;
  p1.tf_max_s -= dt;
  p1.tf_min_s -= dt;
  const Trajectory w = Shifted(r0.trajectory, dt, c.solver.nodes);
  const SolveResult warm = g.Solve(p1, &w);
  OptimalGuidance g2(c.solver);
  const SolveResult cold = g2.Solve(p1);
  REQUIRE(IsFlyable(warm.status));
  REQUIRE(IsFlyable(cold.status));
  CHECK(warm.iterations < cold.iterations);
  CHECK(warm.fuel_kg == Approx(cold.fuel_kg).epsilon(1e-3));
  // Bellman: the remaining optimal fuel is the original minus what the first dt burnt (grids differ).
  CHECK(warm.fuel_kg == Approx(r0.fuel_kg - (c.problem.mass_kg - s.mass_kg)).epsilon(0.01));
}

TEST_CASE("with too little fuel the min-landing-error variant is chosen and lands as close as possible",
          "[optimal_guidance][min_error]") {
  const GuidanceCase c = Load("dtv_fuel_short");
  const OptimalProblem& p = c.problem;
  OptimalGuidance g(c.solver);
  const SolveResult r = g.Solve(p);
  REQUIRE(IsFlyable(r.status));
  CHECK(r.kind == ProblemKind::kMinLandingError);
  CheckPlan(p, r, /*min_error=*/true);
  const double fuel_avail = p.mass_kg - p.mass_dry_kg;
  CHECK(r.fuel_kg <= fuel_avail + 1e-6);
  REQUIRE(r.landing_error_m > 1.0);  // the pad is really out of reach

  // Check with min-fuel solves on a relaxed tank (dry mass lowered so every target is feasible), started
  // from the min-error plan: its landing point is reachable with the fuel available, and a point 2 m
  // closer to the pad on the same line is not (local optimality: the problem is non-convex).
  const TrajectoryPoint land = r.trajectory.points.back();
  Vec3 toward = p.rf_I_m - land.r_I_m;
  toward[0] = 0.0;
  toward.normalize();
  SolverOptions o = c.solver;
  o.auto_min_error = false;
  o.deadline_s = 5.0;
  o.max_iterations = 1000;
  OptimalGuidance ref(o);
  auto fuel_to = [&](const Vec3& target_h) {
    OptimalProblem q = p;
    q.mass_dry_kg = p.mass_dry_kg - 1.0;
    q.rf_I_m = Vec3(p.rf_I_m[0], target_h[1], target_h[2]);
    q.enable_glide_slope = false;  // eq. 32 has no glide slope
    q.lambda1 = 1e-6;              // cost = fuel (the soft-speed and rate terms would trade fuel away)
    q.lambda2 = 0.0;
    const SolveResult rq = ref.Solve(q, &r.trajectory);
    REQUIRE(IsFlyable(rq.status));
    return rq.fuel_kg;
  };
  CHECK(fuel_to(land.r_I_m) <= fuel_avail * 1.01);
  CHECK(fuel_to(land.r_I_m + 2.0 * toward) > fuel_avail);
}

TEST_CASE("unreachable targets are decided by the bound, without an infeasible min-fuel solve",
          "[optimal_guidance][min_error]") {
  GuidanceCase c = Load("dtv_fuel_short");
  c.problem.mass_kg = c.problem.mass_dry_kg + 0.02;  // 20 g: not even a hover of 2 s
  const ReachabilityBound b = BoundReachability(c.problem);
  CHECK(b.fuel_lower_bound_kg > 0.02);
  SolverOptions o = c.solver;
  o.auto_min_error = false;
  OptimalGuidance g(o);
  const SolveResult r = g.Solve(c.problem);
  CHECK(r.status == SolveStatus::kInfeasible);
  CHECK(r.solves == 0);
  CHECK(r.solve_ms < 50.0);  // no NLP: microseconds (margin for a loaded machine)
  // The bound is a true lower bound: the DTV descent needs more than it says.
  const GuidanceCase d = Load("dtv_descent");
  OptimalGuidance g2(d.solver);
  const SolveResult rd = g2.Solve(d.problem);
  REQUIRE(IsFlyable(rd.status));
  CHECK(BoundReachability(d.problem).fuel_lower_bound_kg <= rd.fuel_kg);
  CHECK(BoundReachability(d.problem).tf_lower_bound_s <= rd.tf_s);
}

TEST_CASE("invalid input returns kInvalidInput immediately and never throws", "[optimal_guidance][status]") {
  const GuidanceCase c = Load("dtv_descent");
  OptimalGuidance g(c.solver);
  auto expect_invalid = [&](const OptimalProblem& q) {
    SolveResult r;
    REQUIRE_NOTHROW(r = g.Solve(q));
    CHECK(r.status == SolveStatus::kInvalidInput);
    CHECK(r.solves == 0);
    CHECK(r.solve_ms < 50.0);  // no NLP: microseconds (margin for a loaded machine)
    CHECK_FALSE(r.message.empty());
  };
  OptimalProblem q = c.problem;
  q.r0_I_m[1] = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(q);
  q = c.problem;
  q.mass_kg = q.mass_dry_kg - 1.0;
  expect_invalid(q);
  q = c.problem;
  q.thrust_min_N = q.thrust_max_N + 1.0;
  expect_invalid(q);
  q = c.problem;
  q.tf_min_s = 0.0;
  expect_invalid(q);
  q = c.problem;
  q.tf_min_s = 50.0;
  q.tf_max_s = 40.0;
  expect_invalid(q);
  q = c.problem;
  q.alpha_s_per_m = -1.0;
  expect_invalid(q);
  q = c.problem;
  q.v_max_mps = std::numeric_limits<double>::infinity();
  expect_invalid(q);
  SolverOptions two;
  two.nodes = 2;
  CHECK_THROWS_AS(OptimalGuidance(two), std::invalid_argument);
  CHECK(std::string(ToString(SolveStatus::kSuccess)) == "success");
  CHECK(std::string(ToString(SolveStatus::kDeadline)) == "deadline");
  CHECK(std::string(ToString(Infeasibility::kNone)) == "none");
  CHECK(std::string(ToString(Infeasibility::kThrustBelowWeight)) == "thrust_below_weight");
  CHECK(std::string(ToString(Infeasibility::kMinThrustAboveWeight)) == "min_thrust_above_weight");
  CHECK(std::string(ToString(Infeasibility::kUnreachable)) == "unreachable");
  CHECK(std::string(ToString(Infeasibility::kGlideCone)) == "glide_cone");
  CHECK(std::string(ToString(Infeasibility::kOther)) == "other");
}

TEST_CASE("infeasible problems return kInfeasible quickly", "[optimal_guidance][status]") {
  const GuidanceCase c = Load("dtv_descent");
  SolverOptions o = c.solver;
  o.auto_min_error = false;
  o.deadline_s = 0.5;
  OptimalGuidance g(o);
  {  // minimum thrust above the altitude-derated maximum
    OptimalProblem q = c.problem;
    q.thrust_min_N = 870.0;
    const SolveResult r = g.Solve(q);
    CHECK(r.status == SolveStatus::kInfeasible);
    CHECK(r.solves == 0);
  }
  {  // a pad 2 km away with at most 10 s to get there
    OptimalProblem q = c.problem;
    q.rf_I_m = Vec3(4.0, 2000.0, 0.0);
    q.glide_apex_I_m = Vec3(0.0, 2000.0, 0.0);
    q.tf_max_s = 10.0;
    const SolveResult r = g.Solve(q);
    CHECK(r.status == SolveStatus::kInfeasible);
    CHECK(r.solves == 0);
  }
  {  // target below the glide-slope apex
    OptimalProblem q = c.problem;
    q.rf_I_m[0] = -5.0;
    const SolveResult r = g.Solve(q);
    CHECK(r.status == SolveStatus::kInfeasible);
  }
  {  // the start is far outside the glide cone, hard cone: node 1 cannot be inside it (certificate)
    OptimalProblem q = c.problem;
    q.r0_I_m = Vec3(5.0, 100.0, 0.0);
    q.thrust0_I_N = Vec3(q.mass_kg * 9.80665, 0.0, 0.0);
    SolverOptions hard = o;
    hard.soft_glide_cone = false;
    OptimalGuidance gh(hard);
    const SolveResult r = gh.Solve(q);
    CHECK(r.status == SolveStatus::kInfeasible);
    CHECK(r.infeasibility == Infeasibility::kGlideCone);
    CHECK(r.solves == 0);
  }
}

TEST_CASE("the deadline is honoured within one iteration", "[optimal_guidance][deadline]") {
  const GuidanceCase c = Load("mars_landing");
  SolverOptions o = c.solver;
  OptimalGuidance full(o);
  const SolveResult rf = full.Solve(c.problem);
  REQUIRE(IsFlyable(rf.status));
  REQUIRE(rf.iterations > 5);
  const double iter_ms = rf.solve_ms / rf.iterations;
  o.deadline_s = 3.0 * iter_ms * 1e-3;  // stops around the third iteration
  OptimalGuidance g(o);
  const SolveResult r = g.Solve(c.problem);
  CHECK(r.status == SolveStatus::kDeadline);
  CHECK(r.iterations < rf.iterations);
  // The callback runs once per iteration: at most one iteration past the deadline (x2 and 20 ms for
  // scheduling noise on a shared machine).
  CHECK(r.solve_ms <= 1e3 * o.deadline_s + 2.0 * iter_ms + 20.0);
}

TEST_CASE("exact derivatives pass Ipopt's derivative checker (first and second order)",
          "[optimal_guidance][derivatives]") {
  // Relative perturbation per case: the checker's one-sided differences of rows of size |T|^2 need it
  // matched to the magnitudes (ENGINEERING_NOTES: 1e-6 for |T|^2 ~ 1e5).
  const std::pair<const char*, double> cases[] = {{"dtv_descent", 1e-6}, {"mars_landing", 1e-5}, {"dtv_fuel_short", 1e-6}};
  for (const auto& [name, pert] : cases) {
    INFO(name);
    const GuidanceCase c = Load(name);
    SolverOptions o = c.solver;
    o.nodes = 8;
    OptimalGuidance g(o);
    // At the cold initial guess, and at a solved plan moved off the optimum.
    const SolveResult r = g.Solve(c.problem);
    REQUIRE(IsFlyable(r.status));
    Trajectory moved = r.trajectory;
    for (std::size_t k = 1; k < moved.points.size(); ++k) {
      moved.points[k].thrust_I_N += Vec3(3.0, -2.0, 1.5) * (static_cast<double>(k) * c.problem.thrust_max_N / 900.0);
      moved.points[k].v_I_mps += Vec3(0.1, 0.2, -0.1);
      moved.points[k].mass_kg -= 0.01 * static_cast<double>(k) * c.problem.mass_kg / 60.0;
    }
    for (ProblemKind kind : {ProblemKind::kMinFuel, ProblemKind::kMinLandingError}) {
      for (const Trajectory* at : std::initializer_list<const Trajectory*>{nullptr, &moved}) {
        for (bool second : {false, true}) {
          INFO("kind " << ToString(kind) << (at ? " at moved plan" : " at cold guess") << (second ? " 2nd" : " 1st"));
          const DerivativeCheckReport rep = g.CheckDerivatives(c.problem, kind, at, second, pert);
          REQUIRE(rep.ran);
          INFO(rep.log.substr(0, 4000));
          CHECK(rep.errors == 0);
        }
      }
    }
  }
}

TEST_CASE("Sample interpolates linearly and clamps to the ends", "[optimal_guidance][resample]") {
  Trajectory tr;
  // r(t) = a + b t, v = b, T = c + d t, m = m0 - e t (all linear: interpolation is exact).
  const Vec3 a(1, 2, 3), b(0.5, -1, 2), c(100, 10, -5), d(3, 2, 1);
  for (double t : {0.0, 0.7, 1.5, 4.0}) {
    tr.points.push_back({t, a + b * t, b, c + d * t, 10.0 - 0.1 * t});
  }
  for (double t : {0.0, 0.3, 0.7, 1.2, 2.5, 3.99, 4.0}) {
    const TrajectoryPoint p = Sample(tr, t);
    CHECK(p.t_s == Approx(t));
    CHECK((p.r_I_m - (a + b * t)).norm() < 1e-12);
    CHECK((p.thrust_I_N - (c + d * t)).norm() < 1e-12);
    CHECK(p.mass_kg == Approx(10.0 - 0.1 * t));
  }
  CHECK(Sample(tr, -1.0).r_I_m == tr.points.front().r_I_m);
  CHECK(Sample(tr, 10.0).r_I_m == tr.points.back().r_I_m);
  CHECK(Sample(tr, std::numeric_limits<double>::quiet_NaN()).t_s == 0.0);
  CHECK(Sample(Trajectory{}, 1.0).mass_kg == 0.0);
}

TEST_CASE("Shifted drops the elapsed part and re-grids uniformly", "[optimal_guidance][resample]") {
  Trajectory tr;
  const Vec3 a(1, 2, 3), b(0.5, -1, 2);
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.5 * k;
    tr.points.push_back({t, a + b * t, b, Vec3(100 + t, 0, 0), 10.0 - 0.1 * t});
  }
  const Trajectory s = Shifted(tr, 1.2, 7);
  REQUIRE(s.points.size() == 7);
  CHECK(s.points.front().t_s == 0.0);
  CHECK(s.points.back().t_s == Approx(5.0 - 1.2));
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const double t_old = 1.2 + s.points[k].t_s;
    CHECK(s.points[k].t_s == Approx((5.0 - 1.2) * static_cast<double>(k) / 6.0));
    CHECK((s.points[k].r_I_m - (a + b * t_old)).norm() < 1e-12);
    CHECK(s.points[k].thrust_I_N[0] == Approx(100 + t_old));
  }
  CHECK(Shifted(tr, 99.0, 5).points.back().t_s == 0.0);  // all elapsed: a degenerate plan at the end
  CHECK(Shifted(Trajectory{}, 1.0, 5).points.empty());
}

TEST_CASE("problem files are strict: unknown keys and bad values are located errors", "[optimal_guidance][config]") {
  const std::string good = R"(vehicle: {mass_kg: 60, mass_dry_kg: 52, alpha_s_per_m: 4.0e-5, thrust_min_N: 130,
  thrust_max_N: 900, thrust_rate_max_Nps: 600, tilt_max_deg: 30}
initial: {r_I_m: [100, 0, 0], v_I_mps: [0, 0, 0]}
target: {r_I_m: [4, 10, 0], v_I_mps: [-0.5, 0, 0]}
constraints: {glide_apex_I_m: [0, 10, 0], glide_slope_deg: 30, v_max_mps: 15}
cost: {}
time: {}
)";
  fsvf::ConfigNode ok = fsvf::ConfigNode::LoadString(good, "good.yaml");
  const GuidanceCase c = ReadGuidanceCase(ok);
  CHECK(c.problem.thrust0_I_N[0] == Approx(60 * 9.80665));
  fsvf::ConfigNode bad = fsvf::ConfigNode::LoadString(good + "extra_key: 1\n", "bad.yaml");
  CHECK_THROWS_WITH(ReadGuidanceCase(bad), Catch::Contains("bad.yaml:") && Catch::Contains("extra_key"));
  std::string neg = good;
  neg.replace(neg.find("thrust_min_N: 130"), 17, "thrust_min_N: -1");
  fsvf::ConfigNode badv = fsvf::ConfigNode::LoadString(neg, "neg.yaml");
  CHECK_THROWS_WITH(ReadGuidanceCase(badv), Catch::Contains("neg.yaml:1:") && Catch::Contains("thrust_min_N"));
  CHECK(c.solver.kkt_solver == KktSolver::kStage);
  fsvf::ConfigNode mumps = fsvf::ConfigNode::LoadString(good + "solver: {kkt_solver: mumps}\n", "mumps.yaml");
  CHECK(ReadGuidanceCase(mumps).solver.kkt_solver == KktSolver::kMumps);
  fsvf::ConfigNode badk = fsvf::ConfigNode::LoadString(good + "solver: {kkt_solver: ma57}\n", "badk.yaml");
  CHECK_THROWS_WITH(ReadGuidanceCase(badk), Catch::Contains("badk.yaml:8:22") && Catch::Contains("kkt_solver") &&
                                                Catch::Contains("mumps"));
}

namespace {

// Each certificate on a hand-built problem: it fires (kInfeasible, the right reason, no solve, a message)
// and it does not fire on the feasible neighbour (which then solves).
void ExpectCertificate(OptimalGuidance& g, const OptimalProblem& bad, const OptimalProblem& good, Infeasibility why) {
  const SolveResult r = g.Solve(bad);
  CHECK(r.status == SolveStatus::kInfeasible);
  CHECK(r.infeasibility == why);
  CHECK(r.solves == 0);
  CHECK_FALSE(r.message.empty());
  CHECK(std::isnan(r.landing_error_m));  // no plan: absent, not 0
  CHECK(r.solve_ms < 100.0);            // microseconds in fact; loose for a shared machine
  std::string msg;
  CHECK(CertifyInfeasible(good, g.Options().nodes, false, !g.Options().soft_glide_cone, &msg) == Infeasibility::kNone);
  const SolveResult ok = g.Solve(good);
  CHECK(IsFlyable(ok));
  CHECK(ok.infeasibility == Infeasibility::kNone);
}

}  // namespace

TEST_CASE("infeasibility certificates fire before any solve, each with its reason", "[optimal_guidance][status][certificates]") {
  const GuidanceCase c = Load("dtv_descent");
  SolverOptions o = c.solver;
  o.auto_min_error = false;
  OptimalGuidance g(o);
  const OptimalProblem& p = c.problem;  // 59 kg (52 dry): weight 578.6 N (510 N dry)
  {  // derated T_max 0.95 x 520 = 494 N below the dry weight: cannot stop the 96 m descent
    OptimalProblem bad = p, good = p;
    bad.thrust_max_N = 520.0;
    bad.thrust0_I_N = Vec3(490.0, 0.0, 0.0);
    good.thrust_max_N = 720.0;
    ExpectCertificate(g, bad, good, Infeasibility::kThrustBelowWeight);
  }
  {  // T_min cos(30 deg) = 606 N above the full weight 578.6 N: cannot descend at all
    OptimalProblem bad = p, good = p;
    bad.thrust_min_N = 700.0;
    bad.thrust0_I_N = Vec3(700.0, 0.0, 0.0);
    good.thrust_min_N = 600.0;  // upward part 520 N: below the weight
    good.thrust0_I_N = Vec3(600.0, 0.0, 0.0);
    ExpectCertificate(g, bad, good, Infeasibility::kMinThrustAboveWeight);
  }
  {  // falling at 40 m/s, 96 m above the pad: braking needs >= 120 m at 6.6 m/s^2
    OptimalProblem bad = p, good = p;
    bad.v0_I_mps = Vec3(-40.0, 0.0, 0.0);
    good.v0_I_mps = Vec3(-5.0, 0.0, 0.0);
    ExpectCertificate(g, bad, good, Infeasibility::kUnreachable);
  }
  {  // time window: the pad is 71 m away, at most 2.5 s
    OptimalProblem bad = p, good = p;
    bad.tf_min_s = 1.0;
    bad.tf_max_s = 2.5;
    good.tf_min_s = 1.0;
    ExpectCertificate(g, bad, good, Infeasibility::kUnreachable);
  }
  {  // fuel: 20 g left
    OptimalProblem bad = p, good = p;
    bad.mass_kg = p.mass_dry_kg + 0.02;
    ExpectCertificate(g, bad, good, Infeasibility::kUnreachable);
  }
  {  // hard cone: 3 m up and 100 m from the pad; the neighbour starts inside the cone
    SolverOptions hard = o;
    hard.soft_glide_cone = false;
    OptimalGuidance gh(hard);
    OptimalProblem bad = p, good = p;
    bad.r0_I_m = Vec3(3.0, -100.0, -50.0);
    bad.tf_max_s = good.tf_max_s = 12.0;  // node 1 within 0.41 s: 1.5 m of reach, the cone is 47 m away
    ExpectCertificate(gh, bad, good, Infeasibility::kGlideCone);
  }
}

TEST_CASE("Ipopt's own infeasibility statuses are kInfeasible with reason 'other', never numerical_failure",
          "[optimal_guidance][status]") {
  // No certificate covers this one: the final speed box is reachable vertically, but the thrust-rate
  // limit (1 N/s) keeps the thrust near the hover value, so the 71 m transfer cannot be flown.
  const GuidanceCase c = Load("dtv_descent");
  SolverOptions o = c.solver;
  o.auto_min_error = false;
  OptimalGuidance g(o);
  OptimalProblem q = c.problem;
  q.thrust_rate_max_Nps = 1.0;
  q.tf_max_s = 12.0;
  std::string why;
  REQUIRE(CertifyInfeasible(q, o.nodes, false, true, &why) == Infeasibility::kNone);
  const SolveResult r = g.Solve(q);
  INFO(r.message);
  CHECK(r.status == SolveStatus::kInfeasible);
  CHECK(r.infeasibility == Infeasibility::kOther);
  CHECK(r.solves >= 1);
}

TEST_CASE("a pad outside the glide cone at the start is reached by a min-fuel plan with the soft cone",
          "[optimal_guidance][glide_cone]") {
  const GuidanceCase c = Load("dtv_descent");
  OptimalProblem q = c.problem;
  // Low transfer: 20 m up, 56 m from the pad; the 30 deg cone needs 32 m here (12 m outside).
  q.r0_I_m = Vec3(20.0, -50.0, 25.0);
  q.tf_max_s = 15.0;  // a short descent: node 1 (<= 0.52 s) cannot be in the cone
  REQUIRE(GlideConeMargin(q, q.r0_I_m) < -10.0);
  {  // the hard cone: no min-fuel plan (before the soft cone: the min-error fallback, pad "unreachable")
    SolverOptions hard = c.solver;
    hard.soft_glide_cone = false;
    OptimalGuidance gh(hard);
    const SolveResult rh = gh.Solve(q);
    INFO(rh.message);
    CHECK_FALSE((IsFlyable(rh) && rh.kind == ProblemKind::kMinFuel));
  }
  OptimalGuidance g(c.solver);
  const SolveResult r = g.Solve(q);
  INFO(r.message);
  REQUIRE(IsFlyable(r));
  CHECK(r.kind == ProblemKind::kMinFuel);
  CHECK(r.glide_cone_softened);
  CHECK(r.message.find("glide cone soft") != std::string::npos);
  const TrajectoryPoint& last = r.trajectory.points.back();
  CHECK(r.landing_error_m == Approx(std::hypot(last.r_I_m[1] - q.rf_I_m[1], last.r_I_m[2] - q.rf_I_m[2])).margin(1e-12));
  CHECK(r.landing_error_m <= std::sqrt(2.0) * q.r_tol_m + 1e-6);  // the final box: the pad is reached
  // The re-integrated plan meets every other constraint and ends in the box (the cone only from where it re-enters).
  const Margins m = Reintegrate(q, r.trajectory);
  CHECK(std::abs(m.final.r[1] - q.rf_I_m[1]) < q.r_tol_m + 0.05);
  CHECK(std::abs(m.final.r[2] - q.rf_I_m[2]) < q.r_tol_m + 0.05);
  CHECK(m.min_mass_kg > q.mass_dry_kg - 1e-3);
  // Inside the cone for the second half of the plan (it climbs into it as fast as it can).
  for (const TrajectoryPoint& pt : r.trajectory.points) {
    if (pt.t_s > 0.5 * r.tf_s) CHECK(GlideConeMargin(q, pt.r_I_m) > -0.05);
  }
  // Exact penalty: where the hard cone is feasible (0.6 m outside, node 1 gets in), the soft plan is
  // the hard plan.
  OptimalProblem near = c.problem;
  const Vec3 d = near.r0_I_m - near.glide_apex_I_m;
  near.r0_I_m[0] = near.glide_apex_I_m[0] + std::tan(near.glide_slope_rad) * std::hypot(d[1], d[2]) - 0.6;
  near.thrust0_I_N = Vec3(near.mass_kg * 9.80665, 0.0, 0.0);
  SolverOptions hard_opts = c.solver;
  hard_opts.soft_glide_cone = false;
  OptimalGuidance gh(hard_opts);
  OptimalGuidance gs(c.solver);
  const SolveResult rh = gh.Solve(near);
  const SolveResult rs = gs.Solve(near);
  REQUIRE(IsFlyable(rh));
  REQUIRE(IsFlyable(rs));
  CHECK_FALSE(rh.glide_cone_softened);
  CHECK(rs.glide_cone_softened);
  CHECK(rs.fuel_kg == Approx(rh.fuel_kg).epsilon(1e-4));
  CHECK(rs.worst_cone_margin_m == Approx(rh.worst_cone_margin_m).margin(0.01));
}

TEST_CASE("landing_error_m is the plan's horizontal miss for every kind, NaN without a plan", "[optimal_guidance][min_error]") {
  const GuidanceCase c = Load("dtv_fuel_short");
  OptimalGuidance g(c.solver);
  const SolveResult r = g.Solve(c.problem);
  REQUIRE(IsFlyable(r));
  REQUIRE(r.kind == ProblemKind::kMinLandingError);
  const TrajectoryPoint& last = r.trajectory.points.back();
  CHECK(r.landing_error_m == Approx(std::hypot(last.r_I_m[1] - c.problem.rf_I_m[1], last.r_I_m[2] - c.problem.rf_I_m[2])).margin(1e-12));
  CHECK(r.landing_error_m > 1.0);
  CHECK(std::isnan(SolveResult{}.landing_error_m));
}

TEST_CASE("initial.thrust_I_N: free removes the cost of a fixed first thrust", "[optimal_guidance][free_thrust]") {
  GuidanceCase fixed = Load("dtv_descent");
  fsvf::ConfigNode root = fsvf::ConfigNode::LoadString(
      "name: x\nvehicle: {mass_kg: 59, mass_dry_kg: 52, alpha_s_per_m: 4.0e-5, thrust_min_N: 130, thrust_max_N: 900,"
      " thrust_rate_max_Nps: 600, tilt_max_deg: 30, beta_per_m: 1.0e-4, nu_D: 0.05}\n"
      "initial: {r_I_m: [100, -50, 25], v_I_mps: [0, 0, 0], thrust_I_N: free}\n"
      "target: {r_I_m: [4, -100, 50], v_I_mps: [-0.5, 0, 0]}\n"
      "constraints: {glide_apex_I_m: [0, -100, 50], glide_slope_deg: 30, v_max_mps: 15}\n"
      "cost: {lambda1: 1.0e-3, lambda2: 10}\ntime: {tf_min_s: 5, tf_max_s: 120}\n",
      "free.yaml");
  GuidanceCase free = ReadGuidanceCase(root);
  REQUIRE(free.problem.thrust0_free);
  free.solver = fixed.solver;
  OptimalGuidance g(fixed.solver);
  const SolveResult rf = g.Solve(fixed.problem);
  const SolveResult rr = g.Solve(free.problem);
  REQUIRE(IsFlyable(rf));
  REQUIRE(IsFlyable(rr));
  CheckPlan(free.problem, rr);
  // Node 0's thrust is a variable inside the ring and the tilt cone.
  const Vec3 T0 = rr.trajectory.points.front().thrust_I_N;
  CHECK(T0.norm() >= free.problem.thrust_min_N * (1 - 1e-6));
  CHECK(std::atan2(std::hypot(T0[1], T0[2]), T0[0]) <= free.problem.tilt_max_rad + 1e-6);
  // Fixed at the hover thrust, the 600 N/s rate limit costs the 0.75 s ramp down to T_min: > 1 % fuel
  // (measured 4.5 %); free, the 30-node plan is the 120-node plan (grid error < 0.1 %).
  CHECK(rf.fuel_kg > 1.01 * rr.fuel_kg);
  SolverOptions fine = fixed.solver;
  fine.nodes = 120;
  OptimalGuidance g120(fine);
  const SolveResult r120 = g120.Solve(free.problem);
  REQUIRE(IsFlyable(r120));
  CHECK(rr.fuel_kg == Approx(r120.fuel_kg).epsilon(1e-3));
  // Strict: any other word is a located error.
  fsvf::ConfigNode bad = fsvf::ConfigNode::LoadString(
      "name: x\nvehicle: {mass_kg: 59, mass_dry_kg: 52, alpha_s_per_m: 4.0e-5, thrust_min_N: 130, thrust_max_N: 900,"
      " thrust_rate_max_Nps: 600, tilt_max_deg: 30}\n"
      "initial: {r_I_m: [100, -50, 25], v_I_mps: [0, 0, 0], thrust_I_N: loose}\n"
      "target: {r_I_m: [4, -100, 50], v_I_mps: [-0.5, 0, 0]}\n"
      "constraints: {glide_apex_I_m: [0, -100, 50], glide_slope_deg: 30, v_max_mps: 15}\n"
      "cost: {lambda1: 1.0e-3, lambda2: 10}\ntime: {tf_min_s: 5, tf_max_s: 120}\n",
      "bad.yaml");
  try {
    (void)ReadGuidanceCase(bad);
    FAIL("accepted thrust_I_N: loose");
  } catch (const fsvf::ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Contains("bad.yaml:3:") && Catch::Contains("thrust_I_N") && Catch::Contains("free"));
  }
}

TEST_CASE("path margins between nodes: an analytic dip, and the independent 1 ms re-integration on a long descent",
          "[optimal_guidance][between_nodes]") {
  {  // No gravity, constant thrust up: r_up = 20 - 8 t + 2 t^2 on [0, 4], east = 10: 10 m above a 45 deg
     // cone at both nodes, 2 m at t = 2 between them.
    OptimalProblem p;
    p.gravity_I_mps2 = Vec3::Zero();
    p.alpha_s_per_m = 1e-12;
    p.mass_kg = 10.0;
    p.mass_dry_kg = 5.0;
    p.thrust_min_N = 1.0;
    p.thrust_max_N = 100.0;
    p.tilt_max_rad = 0.5;
    p.glide_slope_rad = 0.25 * fsvf::kPi;
    p.v_max_mps = 100.0;
    p.enable_altitude_thrust = false;
    Trajectory tr;
    const Vec3 T(40.0, 0.0, 0.0);  // 4 m/s^2
    tr.points.push_back({0.0, Vec3(20.0, 10.0, 0.0), Vec3(-8.0, 0.0, 0.0), T, 10.0});
    tr.points.push_back({4.0, Vec3(20.0, 10.0, 0.0), Vec3(8.0, 0.0, 0.0), T, 10.0});
    const PathMargins m = CheckBetweenNodes(p, tr);
    CHECK(m.cone_m == Approx(2.0).margin(1e-9));
    CHECK(m.altitude_m == Approx(12.0).margin(1e-9));
    CHECK(m.speed_mps == Approx(92.0).margin(1e-9));
    CHECK(m.thrust_N == Approx(39.0).margin(1e-9));
    CHECK(m.tilt_rad == Approx(0.5).margin(1e-12));
    const PathMargins no_cone = CheckBetweenNodes(p, tr, false);
    CHECK(std::isnan(no_cone.cone_m));
    CHECK(std::isnan(no_cone.altitude_m));
  }
  for (const char* name : {"dtv_long_descent", "mars_landing", "dtv_descent"}) {
    INFO(name);
    const GuidanceCase c = Load(name);
    OptimalGuidance g(c.solver);
    const SolveResult r = g.Solve(c.problem);
    REQUIRE(IsFlyable(r));
    const Margins ref = Reintegrate(c.problem, r.trajectory);  // 1 ms classical RK4, written independently
    CHECK(r.worst_cone_margin_m == Approx(ref.min_glide_margin_m).margin(0.02));
    CHECK(r.worst_thrust_margin_N == Approx(std::min(ref.min_thrust_margin_N, ref.min_upper_margin_N)).margin(0.002 * c.problem.thrust_max_N));
    if (c.problem.enable_tilt) CHECK(r.worst_tilt_margin_rad == Approx(c.problem.tilt_max_rad - ref.max_tilt_rad).margin(1e-3));
    if (c.problem.enable_max_speed) CHECK(r.worst_speed_margin_mps == Approx(c.problem.v_max_mps - ref.max_speed_mps).margin(0.01));
  }
}

TEST_CASE("a thrust reserve bounds the min-fuel plan's thrust; a reserve that leaves no plan is dropped",
          "[optimal_guidance][reserve]") {
  const GuidanceCase c = Load("dtv_descent");
  auto max_thrust = [](const SolveResult& r) {
    double t = 0.0;
    for (const TrajectoryPoint& q : r.trajectory.points) t = std::max(t, q.thrust_I_N.norm());
    return t;
  };
  OptimalGuidance g(c.solver);
  const SolveResult full = g.Solve(c.problem);
  REQUIRE(IsFlyable(full));
  // The min-fuel descent brakes near the derated maximum (0.95 x 900 N): the reserve must bite.
  REQUIRE(max_thrust(full) > 800.0);
  OptimalProblem reserved = c.problem;
  reserved.thrust_reserve_N = 200.0;  // plan with at most 0.95 x 700 N
  const SolveResult r = g.Solve(reserved);
  REQUIRE(IsFlyable(r));
  CHECK(r.kind == ProblemKind::kMinFuel);
  CHECK(max_thrust(r) <= 0.95 * 700.0 + 1e-6);
  CHECK(r.fuel_kg > full.fuel_kg);  // braking earlier and softer costs fuel
  CheckPlan(c.problem, r);          // and it is a plan of the original problem
  // Falling at 12 m/s 25 m above the target: only (nearly) full thrust brakes in time. With a 400 N
  // reserve (at most 475 N, below the weight) no min-fuel plan exists: the full range is used.
  OptimalProblem fast = c.problem;
  fast.r0_I_m = fast.rf_I_m + Vec3(25.0, 0.0, 0.0);
  fast.v0_I_mps = Vec3(-12.0, 0.0, 0.0);
  fast.glide_apex_I_m = fast.rf_I_m - Vec3(4.0, 0.0, 0.0);
  const SolveResult fast_full = g.Solve(fast);
  REQUIRE(IsFlyable(fast_full));
  REQUIRE(fast_full.kind == ProblemKind::kMinFuel);
  fast.thrust_reserve_N = 400.0;
  const SolveResult dropped = g.Solve(fast);
  REQUIRE(IsFlyable(dropped));
  CHECK(dropped.kind == ProblemKind::kMinFuel);
  CHECK(max_thrust(dropped) > 0.95 * 500.0);
  CHECK(dropped.fuel_kg == Approx(fast_full.fuel_kg).epsilon(1e-3));
  CHECK(dropped.message.find("thrust reserve dropped") != std::string::npos);
  OptimalProblem bad = c.problem;
  bad.thrust_reserve_N = -1.0;
  CHECK(g.Solve(bad).status == SolveStatus::kInvalidInput);
}
