#include "flight_sw/executive/fsw_adapters.hpp"

namespace fsvf::exec {

OptimalPlanSolver::OptimalPlanSolver(const guidance::SolverOptions& options)
    : guidance_(options), nodes_(options.nodes) {}

fsw::PlanResult OptimalPlanSolver::Solve(const fsw::PlanRequest& request) {
  fsw::PlanResult out;
  out.id = request.id;
  out.t_apply_ns = request.t_apply_ns;
  const double shift_s = NsToSeconds(request.t_apply_ns - previous_t_apply_ns_);
  const bool warm = have_previous_ && shift_s >= 0.0 &&
                    (request.problem.rf_I_m - previous_rf_I_m_).norm() < 1e-6 &&
                    shift_s < previous_.points.back().t_s - 1.0;
  guidance::Trajectory guess;
  if (warm) guess = guidance::Shifted(previous_, shift_s, nodes_);
  out.result = guidance_.Solve(request.problem, warm ? &guess : nullptr);
  const bool ok = out.result.status == guidance::SolveStatus::kSuccess ||
                  out.result.status == guidance::SolveStatus::kAcceptable;
  have_previous_ = ok && out.result.trajectory.points.size() >= 2;
  if (have_previous_) {
    previous_ = out.result.trajectory;
    previous_t_apply_ns_ = request.t_apply_ns;
    previous_rf_I_m_ = request.problem.rf_I_m;
  }
  return out;
}

}  // namespace fsvf::exec
