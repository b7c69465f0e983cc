#pragma once
// Loader for config/vehicles/*.yaml into VehicleParams (the simulator's truth model and the flight
// software's design model read the same file). Errors: fsvf::ConfigError "file:line:col: key: reason".
#include <string>

#include "common/config/config_node.hpp"
#include "common/params/vehicle_params.hpp"

namespace fsvf {

/// Reads every vehicle key from `root` (a vehicle file's root mapping), validates ranges and
/// cross-field consistency (dry <= wet mass, T_min < T_max, ...) and calls root.Finish().
[[nodiscard]] VehicleParams LoadVehicle(ConfigNode& root);

/// Convenience: LoadFile + LoadVehicle. `resolved` (optional) receives the root for config.resolved.yaml.
[[nodiscard]] VehicleParams LoadVehicleFile(const std::string& path, ConfigNode* resolved = nullptr);

/// Developer check of a VehicleParams built in code (tests, benches); throws std::invalid_argument.
void ValidateVehicle(const VehicleParams& p);

}  // namespace fsvf
