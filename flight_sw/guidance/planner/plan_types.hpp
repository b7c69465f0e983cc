#pragma once
// Plan request / result exchanged between the flight software core and whoever solves (the
// executive's solver thread, or the FES synchronously). Header-only, guidance types only.
#include <cstdint>

#include "common/time/time.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace fsvf::guidance {

struct PlanRequest {
  std::uint32_t id = 0;
  TimeNs t_request_ns = 0;
  TimeNs t_apply_ns = 0;         ///< the plan's t_s = 0 (for the first plan: when it may be used)
  OptimalProblem problem;
  const char* reason = "";       ///< mvm::ReasonName (static string)
};

struct PlanResult {
  std::uint32_t id = 0;
  TimeNs t_apply_ns = 0;
  SolveResult result;
};

}  // namespace fsvf::guidance
