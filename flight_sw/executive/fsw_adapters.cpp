#include "flight_sw/executive/fsw_adapters.hpp"

namespace fsvf::exec {

OptimalPlanSolver::OptimalPlanSolver(const guidance::SolverOptions& options) : solver_(options) {}

guidance::PlanResult OptimalPlanSolver::Solve(const guidance::PlanRequest& request) {
  return solver_.Solve(request);
}

}  // namespace fsvf::exec
