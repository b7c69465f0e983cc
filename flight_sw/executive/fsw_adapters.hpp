#pragma once
// Adapters that put the real flight software and the plan solver behind the executive's
// interfaces (GncCore, PlanSolver).
#include <optional>
#include <utility>

#include "flight_sw/core/flight_software.hpp"
#include "flight_sw/executive/executive.hpp"
#include "flight_sw/guidance/planner/warm_start_solver.hpp"

namespace fsvf::exec {

/// fsw::FlightSoftware as the G&C task's core.
class FlightSoftwareCore : public GncCore {
 public:
  explicit FlightSoftwareCore(fsw::FlightSoftware& fsw) : fsw_(fsw) {}
  msg::ActuatorCommand Step(const msg::SensorFrame& frame) override { return fsw_.Step(frame); }
  std::optional<guidance::PlanRequest> TakePlanRequest() override { return fsw_.TakePlanRequest(); }
  void OfferPlanResult(guidance::PlanResult&& result) override { fsw_.OfferPlanResult(std::move(result)); }
  [[nodiscard]] const fsw::FlightLogRow& LastLog() const override { return fsw_.LastLog(); }

 private:
  fsw::FlightSoftware& fsw_;
};

/// guidance::WarmStartSolver (Ipopt, warm-started) as the solver thread's PlanSolver.
class OptimalPlanSolver : public PlanSolver {
 public:
  explicit OptimalPlanSolver(const guidance::SolverOptions& options);
  guidance::PlanResult Solve(const guidance::PlanRequest& request) override;

 private:
  guidance::WarmStartSolver solver_;
};

}  // namespace fsvf::exec
