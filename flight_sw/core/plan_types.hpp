#pragma once
// Plan request / result exchanged between the flight software core and whoever solves (the
// executive's solver thread, or the FES synchronously). Header-only, no dependency on control.
#include <cstdint>

#include "common/time/time.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace fsvf::fsw {

struct PlanRequest {
  std::uint32_t id = 0;
  TimeNs t_request_ns = 0;
  TimeNs t_apply_ns = 0;         ///< the plan's t_s = 0 (for the first plan: when it may be used)
  guidance::OptimalProblem problem;
  const char* reason = "";       ///< mvm::ReasonName (static string)
};

struct PlanResult {
  std::uint32_t id = 0;
  TimeNs t_apply_ns = 0;
  guidance::SolveResult result;
};

}  // namespace fsvf::fsw
