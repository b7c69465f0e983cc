#pragma once
// What a run keeps of each solve, for summary.json and the Figure-9 plot (plans.json). Shared by the
// FES and the flight_sw process, so an SVF run folder carries the same plans.json as an FES one.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/core/flight_log.hpp"
#include "flight_sw/guidance/planner/plan_types.hpp"

namespace fsvf::fsw {

struct PlanRecord {
  std::uint32_t id = 0;
  std::string reason;
  double t_request_s = 0, t_apply_s = 0;
  std::string status, kind;
  double solve_ms = 0, tf_s = 0, fuel_kg = 0, max_violation = 0;
  double landing_error_m = 0;  ///< horizontal miss of the plan's end to its target (min-error plans)
  int iterations = 0;
  int kkt_fallbacks = 0;       ///< solves the stage KKT solver handed to MUMPS
  bool applied = false;        ///< set by MarkApplied from the run's events
  std::vector<std::array<double, 3>> r_I_m;  ///< node positions (plot)
};

[[nodiscard]] PlanRecord MakePlanRecord(const guidance::PlanRequest& request, const guidance::PlanResult& result);
/// Sets `applied` on the records whose plan the flight software switched to (kPlanApplied events).
void MarkApplied(const std::vector<MvmEvent>& events, std::vector<PlanRecord>& records);
/// summary.json's "solves" list (no trajectories).
[[nodiscard]] nlohmann::json PlanRecordsJson(const std::vector<PlanRecord>& records);
/// plans.json for scripts/plot_trajectory.py: title, glide slope, pads with their roles, plans.
[[nodiscard]] nlohmann::json PlansJson(const std::string& title, const FlightSwParams& params,
                                       const std::vector<PlanRecord>& records);

}  // namespace fsvf::fsw
