#pragma once
// Runs campaign rows in worker processes (fork + pipes; Ipopt is one solve at a time per process).
// Every row ends as a result file: a worker killed by a signal, a scenario over its wall-clock
// limit, or bad input is an errored row with its reason; nothing is dropped silently.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "facility/campaign/plan.hpp"

namespace fsvf::campaign {

struct RunOptions {
  std::string out_dir;
  int jobs = 2;
  double timeout_s = 60.0;            ///< per scenario, wall clock
  bool resume = false;                ///< skip rows with a valid passed/failed result
  bool failure_folders = false;       ///< failed rows: fly again into DIR/runs/ID (with plots), same digest
  int sample_folders = 0;             ///< this many passed rows also get a run folder (no plots)
  std::string facility = "fes";
  bool progress_tty = false;          ///< one \r progress line instead of log lines
  // Test hooks (hidden options): the worker of these rows raises SIGSEGV / sleeps past the limit.
  std::vector<std::string> inject_crash, inject_hang;
};

struct RunCounts {
  int total = 0, skipped = 0, passed = 0, failed = 0, errored = 0;
  double wall_s = 0;
};

/// Flies one row in this process (the FES, in memory) and returns its result JSON. With `run_dir`
/// the flight writes its run folder there, plots included (`campaign rerun`).
[[nodiscard]] nlohmann::json FlyRow(const Scenario& s, const RunOptions& o, const std::string& run_dir = "");

/// Flies one row as the two-process SVF in lockstep over UDP on loopback (vehicle_sim and flight_sw
/// beside this executable, the same mission, --set and --seed; then svf_verdict), run folder
/// DIR/svf/ID; returns its result JSON (facility svf-lockstep). Port 48000 + 2 (index % 4000).
[[nodiscard]] nlohmann::json FlySvfRow(const Scenario& s, const RunOptions& o);

[[nodiscard]] RunCounts RunRows(const std::vector<Scenario>& rows, const RunOptions& o);

}  // namespace fsvf::campaign
