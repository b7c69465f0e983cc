#include "flight_sw/guidance/planner/warm_start_solver.hpp"

namespace fsvf::guidance {

WarmStartSolver::WarmStartSolver(const SolverOptions& options)
    : guidance_(options), nodes_(options.nodes) {}

PlanResult WarmStartSolver::Solve(const PlanRequest& request) {
  PlanResult out;
  out.id = request.id;
  out.t_apply_ns = request.t_apply_ns;
  const double shift_s = NsToSeconds(request.t_apply_ns - previous_t_apply_ns_);
  const bool warm = have_previous_ && shift_s >= 0.0 &&
                    (request.problem.rf_I_m - previous_rf_I_m_).norm() < 1e-6 &&
                    shift_s < previous_.points.back().t_s - 1.0;
  guess_.points.clear();
  if (warm) guess_ = Shifted(previous_, shift_s, nodes_);
  out.result = guidance_.Solve(request.problem, warm ? &guess_ : nullptr);
  have_previous_ = IsFlyable(out.result);
  if (have_previous_) {
    previous_ = out.result.trajectory;
    previous_t_apply_ns_ = request.t_apply_ns;
    previous_rf_I_m_ = request.problem.rf_I_m;
  }
  return out;
}

}  // namespace fsvf::guidance
