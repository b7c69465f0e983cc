#pragma once
// Aggregates a campaign folder: results/*.json + manifest.csv (+ selection.txt, campaign.json) ->
// runs.csv, solves.csv, summary.json, junit.xml. Formats: docs/campaign.md.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "facility/campaign/campaign_spec.hpp"
#include "facility/campaign/plan.hpp"

namespace fsvf::campaign {

/// The columns of runs.csv before the d.NAME columns (the report's contract: append only).
[[nodiscard]] const std::vector<std::string>& RunsColumns();
/// The columns after the `d.NAME` ones (appended later: columns are never inserted): the truth's
/// braking certificate of the first propulsion fault in flight, empty without one.
[[nodiscard]] const std::vector<std::string>& RunsTailColumns();

/// Requirement criteria a verdict failure sentence breaks ("no touchdown" breaks every landing one).
[[nodiscard]] std::vector<std::string> CriteriaOfFailure(const std::string& sentence);

/// The summary's coverage.cannot_brake key a row counts in, from its `infeasibility` and
/// `braking_bound_mps` metrics (certified: bound > 0.6 m/s): "declared_certified",
/// "declared_not_certified", "certified_not_declared" (nothing declared at all), or "" (none).
[[nodiscard]] std::string CannotBrakeCoverageKey(const nlohmann::json& infeasibility,
                                                 const nlohmann::json& braking_bound_mps);

/// campaign.json: what merge needs of the campaign file (name, seed, requirements).
void WriteCampaignMeta(const std::string& out_dir, const CampaignSpec& spec);
/// The selection run last (selection.txt: ids) or every manifest row.
void WriteSelection(const std::string& out_dir, const std::vector<Scenario>& rows);

/// Writes the merged outputs; returns summary.json's object. Exit code: MergeExitCode(summary).
[[nodiscard]] nlohmann::json Merge(const std::string& out_dir);
/// 0 all passed, 1 some failed, 3 errored rows or not reconciled.
[[nodiscard]] int MergeExitCode(const nlohmann::json& summary);

}  // namespace fsvf::campaign
