#pragma once
// The plan of a campaign: one Scenario per row (base mission + --set overrides + seed), generated
// deterministically from the campaign file; the manifest (manifest.csv) that stores it; stratified
// samples and shards. Pure functions of their inputs (no clock, no global state).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "facility/campaign/campaign_spec.hpp"

namespace fsvf::campaign {

struct Scenario {
  std::string id;          ///< CLASS-variant-vehicle-NNNN (NNNN = index in its group), unique
  std::string cls, variant, vehicle;
  int index = 0;           ///< row index in the whole plan
  std::uint64_t seed = 0;  ///< mission seed (--seed), from the campaign seed and the index
  std::string base;        ///< base mission file
  std::string vehicle_file;
  std::vector<std::string> overrides;  ///< "key.path=value", applied in order, --seed last
  std::string expected;    ///< "landing:PAD" (the criteria's outcome and pad)
  std::vector<std::string> requirements;  ///< requirement ids this row verifies
  std::string factor;      ///< dispersion campaigns: "name=value", else ""
  double pad_east_m = 0.0, pad_north_m = 0.0;  ///< the criteria's pad
  std::vector<std::pair<std::string, double>> dispersed;  ///< d.NAME columns (NAME = key[.axis])
};

/// splitmix64 (Steele, Lea, Flood 2014): the seed of row `index` is a function of both only.
[[nodiscard]] std::uint64_t SplitMix64(std::uint64_t x);
[[nodiscard]] std::uint64_t ScenarioSeed(std::uint64_t campaign_seed, int index);

/// Every row of the campaign, groups in class x variant x vehicle order (throws ConfigError).
[[nodiscard]] std::vector<Scenario> Plan(const CampaignSpec& spec);

/// The d.NAME columns of a plan (union over rows, in first-seen order).
[[nodiscard]] std::vector<std::string> DispersedNames(const std::vector<Scenario>& plan);

/// A deterministic stratified sample of about n rows: every class x variant x vehicle group is
/// present (at least one row each), rows evenly spaced within a group; plan order kept.
[[nodiscard]] std::vector<Scenario> StratifiedSample(const std::vector<Scenario>& plan, int n);
/// Rows whose position in `rows` is i modulo n (shard "i/n", 0-based).
[[nodiscard]] std::vector<Scenario> Shard(const std::vector<Scenario>& rows, int i, int n);

/// The shell command that reruns a row alone (build/bin/fes ... --set ... --seed S --out OUT_DIR,
/// default out/rerun/ID).
[[nodiscard]] std::string RerunCommand(const Scenario& s, const std::string& out_dir = "");
/// Single-quotes a word for sh.
[[nodiscard]] std::string ShellQuote(const std::string& word);

/// manifest.csv: one line per row (columns in docs/campaign.md).
void WriteManifest(const std::string& path, const std::vector<Scenario>& plan);
[[nodiscard]] std::vector<Scenario> ReadManifest(const std::string& path);

}  // namespace fsvf::campaign
