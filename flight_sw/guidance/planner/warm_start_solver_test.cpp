// WarmStartSolver: the guess of a warm re-plan is the previous plan shifted to the new t_apply and
// sampled at the new node times (reference: the previous plan's node values, interpolated here by
// hand), and a changed target or a failed plan gives a cold solve.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "flight_sw/guidance/planner/warm_start_solver.hpp"
#include "flight_sw/guidance/optimal/tools/problem_yaml.hpp"

namespace {

using fsvf::Vec3;
using namespace fsvf::guidance;

// The previous plan at time t (since its start), linear between its nodes: written out here rather
// than calling Sample, so that the test does not share the code it checks.
TrajectoryPoint At(const Trajectory& tr, double t) {
  const auto& P = tr.points;
  for (std::size_t k = 1; k < P.size(); ++k) {
    if (t <= P[k].t_s) {
      const double w = (t - P[k - 1].t_s) / (P[k].t_s - P[k - 1].t_s);
      TrajectoryPoint q;
      q.t_s = t;
      q.r_I_m = (1 - w) * P[k - 1].r_I_m + w * P[k].r_I_m;
      q.v_I_mps = (1 - w) * P[k - 1].v_I_mps + w * P[k].v_I_mps;
      q.thrust_I_N = (1 - w) * P[k - 1].thrust_I_N + w * P[k].thrust_I_N;
      q.mass_kg = (1 - w) * P[k - 1].mass_kg + w * P[k].mass_kg;
      return q;
    }
  }
  return P.back();
}

}  // namespace

TEST_CASE("a warm re-plan's guess at node k is the shifted plan sampled at t_k", "[planner][warm_start]") {
  GuidanceCase c = LoadGuidanceCase(std::string(FSVF_SOURCE_DIR) + "/config/guidance/dtv_descent.yaml");
  c.solver.deadline_s = 10.0;
  WarmStartSolver solver(c.solver);
  PlanRequest first;
  first.id = 1;
  first.t_apply_ns = 2'000'000'000;
  first.problem = c.problem;
  const PlanResult r1 = solver.Solve(first);
  REQUIRE(IsFlyable(r1.result));
  CHECK(solver.LastGuess().points.empty());  // the first plan is cold

  // 0.7 s later (not a multiple of the node spacing: node k of the old plan is not the answer).
  const double shift_s = 0.7;
  const TrajectoryPoint s = At(r1.result.trajectory, shift_s);
  PlanRequest second = first;
  second.id = 2;
  second.t_apply_ns = first.t_apply_ns + 700'000'000;
  second.problem.r0_I_m = s.r_I_m;
  second.problem.v0_I_mps = s.v_I_mps;
  second.problem.thrust0_I_N = s.thrust_I_N;
  second.problem.mass_kg = s.mass_kg;
  const PlanResult r2 = solver.Solve(second);
  REQUIRE(IsFlyable(r2.result));
  const Trajectory& guess = solver.LastGuess();
  REQUIRE(guess.points.size() == static_cast<std::size_t>(c.solver.nodes));
  const double span_s = r1.result.trajectory.points.back().t_s - shift_s;
  for (int k = 0; k < c.solver.nodes; ++k) {
    INFO("node " << k);
    const double t_k = span_s * k / (c.solver.nodes - 1);
    const TrajectoryPoint ref = At(r1.result.trajectory, shift_s + t_k);
    const TrajectoryPoint& g = guess.points[static_cast<std::size_t>(k)];
    CHECK(g.t_s == Approx(t_k).margin(1e-9));
    CHECK((g.r_I_m - ref.r_I_m).norm() < 1e-9);
    CHECK((g.v_I_mps - ref.v_I_mps).norm() < 1e-9);
    CHECK((g.thrust_I_N - ref.thrust_I_N).norm() < 1e-9);
    CHECK(g.mass_kg == Approx(ref.mass_kg).margin(1e-12));
  }
  // The warm start pays: fewer iterations than the cold first plan.
  CHECK(r2.result.iterations < r1.result.iterations);

  // A new target: cold.
  PlanRequest third = second;
  third.id = 3;
  third.t_apply_ns = second.t_apply_ns + 500'000'000;
  third.problem.rf_I_m[1] += 5.0;
  third.problem.glide_apex_I_m[1] += 5.0;
  (void)solver.Solve(third);
  CHECK(solver.LastGuess().points.empty());
}
