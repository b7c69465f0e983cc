#pragma once
// Two campaign folders compared row by row (campaign diff A B): the rows whose verdict, command
// digest, failure reason or key facts changed, matched by (id, facility). Two revisions of the
// software, two batch backends (local, Slurm, GNU parallel: identical but for timing), two campaign
// seeds (the same ids, other scenarios: the seed column says so). Pure: tables in, JSON out.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fsvf::campaign {

/// runs.csv as read: its header and rows (csv.hpp).
struct RunsTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// The columns not compared: host timing (wall_s, solve_ms_*) and the rerun command (it holds the
/// folder's paths). Every other column of either table is: what a row is (seed, dispersions, pads),
/// what happened (status, verdict, reason, command_digest) and the judged facts.
[[nodiscard]] bool IgnoredInDiff(const std::string& column);

/// {"rows_a", "rows_b", "matched", "only_a": [ids], "only_b": [ids], "changed": [{"id", "facility",
///  "changes": {column: [a, b]}}], "status_changes": {"passed->failed": n, ...}, "identical": bool}.
/// Throws std::runtime_error when a table lacks the id, facility or status column.
[[nodiscard]] nlohmann::json DiffRuns(const RunsTable& a, const RunsTable& b);

/// Reads DIR/runs.csv (throws std::runtime_error naming the file).
[[nodiscard]] RunsTable ReadRunsTable(const std::string& campaign_dir);

}  // namespace fsvf::campaign
