#pragma once
// The plan solver of the flight software: one OptimalGuidance instance (one Ipopt solve at a time),
// warm-started from the previous plan shifted to the new t_apply when the previous solve was flyable
// and the target is the same. Used synchronously by the FES and, behind the executive's PlanSolver
// interface, on the flight_sw solver thread. Allocates (not for the cyclic path).
#include "common/math/types.hpp"
#include "common/time/time.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"
#include "flight_sw/guidance/planner/plan_types.hpp"

namespace fsvf::guidance {

class WarmStartSolver {
 public:
  explicit WarmStartSolver(const SolverOptions& options);
  [[nodiscard]] PlanResult Solve(const PlanRequest& request);
  /// The warm-start guess the last Solve handed to the optimiser (empty after a cold solve): the
  /// previous plan shifted to the new t_apply, sampled at the new nodes. For tests and logs.
  [[nodiscard]] const Trajectory& LastGuess() const { return guess_; }

 private:
  OptimalGuidance guidance_;
  int nodes_;
  bool have_previous_ = false;
  TimeNs previous_t_apply_ns_ = 0;
  Vec3 previous_rf_I_m_ = Vec3::Zero();
  Trajectory previous_;
  Trajectory guess_;
};

}  // namespace fsvf::guidance
