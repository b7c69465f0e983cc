#pragma once
// One campaign row's result (results/ID.json): the run record flattened to the runs.csv columns,
// plus the solves and the modes/transitions flown (coverage). Written atomically (tmp + rename).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "facility/campaign/plan.hpp"
#include "facility/fes/fes_runner.hpp"

namespace fsvf::campaign {

/// The result of a flown row: status passed/failed (the verdict), metrics (null when absent).
[[nodiscard]] nlohmann::json FlownResult(const Scenario& s, const facility::FesResult& r, double wall_s,
                                         const std::string& facility);
/// An errored row: the infrastructure failed (crash, timeout, killed worker, bad input), with why.
[[nodiscard]] nlohmann::json ErroredResult(const Scenario& s, const std::string& reason, double wall_s,
                                           const std::string& facility);

/// The key of a row's result file: the id for the FES, "ID.svf-lockstep" for the SVF's.
[[nodiscard]] std::string ResultKey(const std::string& id, const std::string& facility);
[[nodiscard]] std::string ResultPath(const std::string& out_dir, const std::string& id);
/// Writes DIR/results/ID.json through ID.json.tmp + rename (a reader never sees half a file).
void WriteResult(const std::string& out_dir, const std::string& id, const nlohmann::json& result);
/// The result of row `id` (a ResultKey) if its file exists and is valid (parses, names the row, has a status);
/// else nullopt and `error` says why ("" when there is no file).
[[nodiscard]] std::optional<nlohmann::json> ReadResult(const std::string& out_dir, const std::string& id,
                                                       std::string& error);

}  // namespace fsvf::campaign
