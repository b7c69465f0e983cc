#pragma once
// Run-folder outputs shared by the vehicle_sim executable and (later) the FES runner:
// summary.json pieces and config.resolved.yaml.
#include <string>

#include <nlohmann/json.hpp>

#include "common/params/mission_params.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::vsim {

[[nodiscard]] nlohmann::json ToJson(const SimCounters& c);
[[nodiscard]] nlohmann::json ToJson(const TouchdownRecord& td);
[[nodiscard]] nlohmann::json ToJson(const TruthState& t);

/// Writes config.resolved.yaml: git revision, version, seeds, the resolved vehicle and mission trees.
void WriteResolvedConfig(const std::string& path, const LoadedMission& loaded,
                         const std::string& mission_path);

}  // namespace fsvf::vsim
