#pragma once
// Two campaign folders compared row by row (campaign diff A B): the rows whose verdict, command
// digest, failure reason or key facts changed, matched by (id, facility). Two revisions of the
// software, two batch backends (local, Slurm, GNU parallel: identical but for timing), two campaign
// seeds (the same ids, other scenarios: the seed column says so). Pure: tables in, JSON out.
#include <cstdint>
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

/// What a runs.csv column says of a row, in the order a changed row is told: what happened
/// (status, verdict, reason, modes, declarations), the judged facts, the command digest, and what the
/// row is (seed, dispersions d.*, pads, class, expected...: the scenario, counted but not listed).
enum class DiffColumnKind : std::uint8_t { kOutcome, kFact, kDigest, kScenario };
[[nodiscard]] DiffColumnKind KindOfColumn(const std::string& column);

/// One changed row of DiffRuns' "changed" in one line: "ID (FACILITY): col a -> b; ...", outcome
/// columns first, then facts, then the digest, then "N scenario columns"; an empty value is "null".
[[nodiscard]] std::string DescribeChangedRow(const nlohmann::json& row);

/// The changed rows in the order an engineer reads them: a changed status first, then a changed
/// outcome, then a changed fact, then the rest; by id within each.
[[nodiscard]] nlohmann::json RowsByImportance(const nlohmann::json& changed);

/// The largest change of each key fact that changed (landing error, touchdown speed, tilt, rate,
/// fuel): {column: {"id", "a", "b", "delta"}}, numbers only (a null on either side is not a delta).
[[nodiscard]] nlohmann::json LargestFactChanges(const nlohmann::json& changed);

/// Reads DIR/runs.csv (throws std::runtime_error naming the file).
[[nodiscard]] RunsTable ReadRunsTable(const std::string& campaign_dir);

}  // namespace fsvf::campaign
