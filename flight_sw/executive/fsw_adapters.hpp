#pragma once
// Adapters that put the real flight software and the Ipopt guidance behind the executive's
// interfaces (GncCore, PlanSolver).
#include <memory>

#include "flight_sw/core/flight_software.hpp"
#include "flight_sw/executive/executive.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace fsvf::exec {

/// fsw::FlightSoftware as the G&C task's core.
class FlightSoftwareCore : public GncCore {
 public:
  explicit FlightSoftwareCore(fsw::FlightSoftware& fsw) : fsw_(fsw) {}
  msg::ActuatorCommand Step(const msg::SensorFrame& frame) override { return fsw_.Step(frame); }
  std::optional<fsw::PlanRequest> TakePlanRequest() override { return fsw_.TakePlanRequest(); }
  void OfferPlanResult(fsw::PlanResult&& result) override { fsw_.OfferPlanResult(std::move(result)); }
  [[nodiscard]] const fsw::FlightLogRow& LastLog() const override { return fsw_.LastLog(); }

 private:
  fsw::FlightSoftware& fsw_;
};

/// One OptimalGuidance instance (one Ipopt solve at a time). Warm-starts from the previous plan
/// shifted to the new t_apply when the previous solve succeeded and the target is the same.
class OptimalPlanSolver : public PlanSolver {
 public:
  explicit OptimalPlanSolver(const guidance::SolverOptions& options);
  fsw::PlanResult Solve(const fsw::PlanRequest& request) override;

 private:
  guidance::OptimalGuidance guidance_;
  int nodes_;
  bool have_previous_ = false;
  TimeNs previous_t_apply_ns_ = 0;
  Vec3 previous_rf_I_m_ = Vec3::Zero();
  guidance::Trajectory previous_;
};

}  // namespace fsvf::exec
