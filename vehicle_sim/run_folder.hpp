#pragma once
// Run-folder outputs shared by the vehicle_sim executable and (later) the FES runner:
// summary.json pieces and config.resolved.yaml.
#include <string>

#include <nlohmann/json.hpp>

#include "vehicle_sim/sim_mission.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::vsim {

[[nodiscard]] nlohmann::json ToJson(const SimCounters& c);
[[nodiscard]] nlohmann::json ToJson(const TouchdownRecord& td);
[[nodiscard]] nlohmann::json ToJson(const TruthState& t);

/// Writes config.resolved.yaml and vehicle.resolved.yaml into the folder of `path` (which must end in
/// config.resolved.yaml): WriteResolvedMission (common/config/resolved_config.hpp) with the seeds.
void WriteResolvedConfig(const std::string& path, const LoadedMission& loaded,
                         const std::string& mission_path);

}  // namespace fsvf::vsim
