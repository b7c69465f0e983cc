#pragma once
// The functional engineering simulator: vehicle simulator and flight software in one process.
//
// Deterministic: every period the simulator senses, the flight software steps, and a plan request
// is solved synchronously by the same solver adapter the real-time executive uses; the core switches
// to the plan exactly at its t_apply. Runs as fast as the CPU allows (realtime_factor in the summary).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/params/mission_params.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/core/plan_record.hpp"
#include "vehicle_sim/fes/pass_criteria.hpp"

namespace fsvf::fes {

/// A mission file loaded for the FES: vehicle, simulator part, flight-software part, criteria.
struct FesMission {
  std::string path;
  LoadedMission sim;
  fsw::FlightSwParams fsw;
  PassCriteria criteria;
};

/// Loads and validates everything (throws ConfigError "file:line:col: key: reason").
[[nodiscard]] FesMission LoadFesMission(const std::string& mission_path,
                                        const std::string& vehicle_override = "");

struct FesOptions {
  std::string out_dir;         ///< empty: nothing written (tests, campaigns in memory)
  bool plot = true;            ///< trajectory.png via scripts/plot_trajectory.py (/usr/bin/python3)
  double stop_after_shutdown_s = 0.5;  ///< keep simulating this long after engine off
  /// The FES overrides the mission's guidance.deadline_s with this (wall-clock deadline): a run must
  /// not depend on machine load. <= 0 keeps the mission's value (e.g. to study deadline effects).
  double solver_deadline_s = 60.0;
};

struct FesResult {
  Verdict verdict;
  FlightFacts facts;
  std::vector<fsw::PlanRecord> solves;
  std::vector<int> mode_sequence;
  double sim_time_s = 0;
  double wall_time_s = 0;
  double realtime_factor = 0;
  /// Thread CPU time of the whole run (robust on a shared machine: waiting to be scheduled is not
  /// counted) and the wall-time split: sim = Sense + Advance, fsw = Step, solver = synchronous solves.
  double cpu_time_s = 0;
  double realtime_factor_cpu = 0;
  double sim_wall_s = 0, fsw_wall_s = 0, solver_wall_s = 0;
  nlohmann::json summary;       ///< what summary.json holds
  std::string command_digest;   ///< FNV-1a of every command's bytes (equivalence checks)
};

/// Flies the mission. Off-nominal events are counted and reported in the summary; never throws
/// after construction except for output I/O errors (std::runtime_error naming the file).
[[nodiscard]] FesResult RunFes(const FesMission& mission, const FesOptions& options);

}  // namespace fsvf::fes
