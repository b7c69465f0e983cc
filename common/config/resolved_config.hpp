#pragma once
// config.resolved.yaml: the mission exactly as a run used it, written beside the run's outputs.
//
// The file is a valid mission file (`fes --mission RUN/config.resolved.yaml` flies the run again, bit
// for bit): the mission's resolved tree at top level (every value read, defaults included, units as
// in the file's key names, numbers in their shortest round-trip form), `vehicle:` naming
// vehicle.resolved.yaml written beside it (the vehicle's resolved tree, a valid vehicle file), and
// the provenance (version, git revision, source files, seeds, overrides) as comments at the top.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "common/config/config_node.hpp"

namespace fsvf {

inline constexpr const char* kResolvedMissionFile = "config.resolved.yaml";
inline constexpr const char* kResolvedVehicleFile = "vehicle.resolved.yaml";

/// What the comments record besides what the trees know (their files, the overrides applied).
/// (Not run::Provenance, the run record's: that one is written to summary.json.)
struct ResolvedProvenance {
  /// Seeds in use, e.g. {"mission", 7}, {"sensors", ...}: derived seeds are their owner's business.
  std::vector<std::pair<std::string, std::uint64_t>> seeds;
};

/// The YAML of config.resolved.yaml without comments: the mission's ResolvedFile() with
/// `vehicle: vehicle.resolved.yaml`. Equal for a run and its rerun (e.g. for a config digest).
[[nodiscard]] std::string ResolvedMissionYaml(const ConfigNode& mission_root);
/// The YAML of vehicle.resolved.yaml without comments.
[[nodiscard]] std::string ResolvedVehicleYaml(const ConfigNode& vehicle_root);

/// The text of config.resolved.yaml: comments (version, git revision, mission and vehicle files as
/// loaded, seeds, `mission_root.Overrides()`), then ResolvedMissionYaml().
[[nodiscard]] std::string ResolvedMissionText(const ConfigNode& mission_root, const ConfigNode& vehicle_root,
                                              const ResolvedProvenance& provenance);
/// The text of vehicle.resolved.yaml (same comments, then ResolvedVehicleYaml()).
[[nodiscard]] std::string ResolvedVehicleText(const ConfigNode& mission_root, const ConfigNode& vehicle_root,
                                              const ResolvedProvenance& provenance);

/// Writes run_dir/config.resolved.yaml and run_dir/vehicle.resolved.yaml (throws std::runtime_error
/// naming the file on an I/O error).
void WriteResolvedMission(const std::filesystem::path& run_dir, const ConfigNode& mission_root,
                          const ConfigNode& vehicle_root, const ResolvedProvenance& provenance);

}  // namespace fsvf
