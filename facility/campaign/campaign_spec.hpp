#pragma once
// A campaign file (config/campaigns/*.yaml) as the planner reads it: classes with their base mission
// and counts per variant x vehicle, scenario parameters (grids and distributions), truth-model
// dispersions per variant, fault kinds, requirements. Grammar: docs/campaign.md.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fsvf::campaign {

/// How one value is chosen: a grid (enumerated, full factorial over a group's grid parameters),
/// uniform [lo, hi], normal (3-sigma stated, redrawn until inside `bounds`) or a uniform choice.
struct Distribution {
  enum class Kind { kGrid, kUniform, kNormal, kChoice };
  Kind kind = Kind::kUniform;
  std::vector<double> numbers;     ///< grid / choice values (numeric parameters)
  std::vector<std::string> texts;  ///< grid / choice values (text parameters, e.g. fault_kind)
  double lo = 0.0, hi = 0.0;       ///< uniform range, or the bounds of a normal
  double mean = 0.0, sigma3 = 0.0; ///< normal
  [[nodiscard]] std::size_t Size() const { return texts.empty() ? numbers.size() : texts.size(); }
};

struct ParamSpec {
  std::string name;  ///< one of the known scenario parameters (KnownParams())
  Distribution dist;
};

/// A truth-model dispersion set through a mission key.
struct DispersionSpec {
  std::string key;          ///< mission key path, e.g. dispersions.drag_scale, initial.r_I_m
  Distribution dist;
  std::string offset_from;  ///< "" or a vehicle-file path (mass.mass_wet_kg): the draw is added to it
  std::vector<int> axes;    ///< vector key: the components drawn (others 0); empty: a scalar key
  bool enabled = true;      ///< false: kept in the file, not applied (key not yet read by vehicle_sim)
};

struct FaultKindSpec {
  std::vector<std::string> vehicles;
  bool enabled = true;
};

struct ClassSpec {
  std::string name;  ///< 1D, 3D, RTG
  std::string base;  ///< base mission, relative to the working directory (as printed in reruns)
  std::map<std::string, std::map<std::string, int>> counts;  ///< variant -> vehicle -> rows
  std::vector<ParamSpec> params;
};

/// Fault rows that no flight can use: every `every`-th row of a fault group gets a thrust range
/// with T_max below weight or T_min above weight (kinds alternate) and expects that declaration.
struct InfeasibleSpec {
  int every = 0;                   ///< 0: none
  std::vector<std::string> kinds;  ///< thrust_below_weight, min_thrust_above_weight
};

struct VariantSpec {
  std::string name;  ///< nominal, robust, fault
  std::vector<ParamSpec> params;
  std::vector<DispersionSpec> dispersions;
  std::map<std::string, FaultKindSpec> fault_kinds;
  InfeasibleSpec infeasible;
  /// `landing_criteria: {allow_cannot_brake: true}`: the variant's landing rows also accept a
  /// `cannot_brake` declaration the truth's braking certificate confirms (pass_criteria.allow_cannot_brake).
  bool allow_cannot_brake = false;
};

struct Requirement {
  std::string id, criterion, text;
};

/// One factor at a time (dispersion_*.yaml): every group's rows are repeated for each value.
struct FactorSpec {
  std::string name;              ///< e.g. sensor_noise_scale
  std::string key;               ///< mission key it sets
  std::vector<double> values;
  std::string offset_from;       ///< as DispersionSpec
};

struct CampaignSpec {
  std::string path;
  std::string name;
  std::uint64_t seed = 1;
  double timeout_s = 60.0;
  std::map<std::string, std::string> vehicles;  ///< single/triple -> vehicle file (working-dir relative)
  std::vector<Requirement> requirements;
  std::vector<ClassSpec> classes;
  std::vector<VariantSpec> variants;
  std::optional<FactorSpec> factor;
};

/// The scenario parameters the planner knows, in the order draws and grid digits are taken.
[[nodiscard]] const std::vector<std::string>& KnownClassParams();
[[nodiscard]] const std::vector<std::string>& KnownVariantParams();
/// The criteria a requirement may name (they map onto the verdict's failure sentences).
[[nodiscard]] const std::vector<std::string>& KnownCriteria();

/// Reads and validates a campaign file (ConfigError "file:line:col: key: reason").
[[nodiscard]] CampaignSpec LoadCampaign(const std::string& path);

}  // namespace fsvf::campaign
