#pragma once
// The functional engineering simulator: vehicle simulator and flight software in one process.
//
// Deterministic: every period the simulator senses, the flight software steps, and a plan request
// is solved synchronously by the same warm-start solver the flight_sw process uses; the core switches
// to the plan exactly at its t_apply. Runs as fast as the CPU allows (realtime_factor in the record).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/run/run_record.hpp"
#include "facility/mission/mission_file.hpp"
#include "flight_sw/core/plan_record.hpp"

namespace fsvf::facility {

struct FesOptions {
  std::string out_dir;         ///< empty: nothing written (tests, campaigns in memory)
  bool plot = true;            ///< trajectory.png and timeseries.png (/usr/bin/python3 scripts)
  double stop_after_shutdown_s = 0.5;  ///< keep simulating this long after engine off
  /// The FES overrides the mission's guidance.deadline_s with this (wall-clock deadline): a run must
  /// not depend on machine load. <= 0 keeps the mission's value (e.g. to study deadline effects).
  double solver_deadline_s = 60.0;
  /// Who flew the run when it is not a user (a campaign: its row id, class, variant): written as
  /// summary.json `details.campaign` and shown in the plots' titles; null: none.
  nlohmann::json campaign_row = nullptr;
};

struct FesResult {
  run::RunRecord record;        ///< what summary.json holds (verdict, facts, counters, provenance)
  std::vector<fsw::PlanRecord> solves;
  /// Thread CPU time of the whole run (robust on a shared machine: waiting to be scheduled is not
  /// counted) and the wall-time split: sim = Sense + Advance, fsw = Step, solver = synchronous solves.
  double sim_time_s = 0, wall_time_s = 0, realtime_factor = 0;
  double cpu_time_s = 0, realtime_factor_cpu = 0;
  double sim_wall_s = 0, fsw_wall_s = 0, solver_wall_s = 0;
  [[nodiscard]] bool Pass() const { return record.verdict && record.verdict->pass; }
  [[nodiscard]] const std::string& CommandDigest() const { return *record.command_digest; }
};

/// Flies the mission. Off-nominal events are counted and reported in the record; never throws
/// after construction except for output I/O errors (std::runtime_error naming the file).
[[nodiscard]] FesResult RunFes(const MissionFile& mission, const FesOptions& options);

/// Draws trajectory.png and timeseries.png of a run folder (Debian's /usr/bin/python3); returns
/// false and leaves plot.err in the folder if a plot failed.
bool PlotRunFolder(const std::string& run_dir);

}  // namespace fsvf::facility
