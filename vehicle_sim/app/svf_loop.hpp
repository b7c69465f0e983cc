#pragma once
// vehicle_sim as the SVF's real-time simulator (the Speedgoat of the reference set-up): sends a
// SensorFrame per G&C period over the link and applies the flight software's ActuatorCommand.
//   lockstep: integrates step k -> k+1 only after the command for step k (host speed irrelevant);
//   realtime: paces sim time to CLOCK_MONOTONIC with absolute clock_nanosleep; each release drains
//             the link and applies the newest command unless it is stale (older than
//             ValidityLimits::stale_age_periods), else holds the last one; the run ends invalid when
//             the command in effect gets too old, when this loop itself stalls, when too many
//             commands are lost, or when the peer is lost (link/realtime_health.hpp, docs/svf.md).
#include <string>
#include <vector>

#include "common/config/config_node.hpp"

namespace fsvf::vsim {

struct SvfVehicleConfig {
  std::string mission_path;
  std::string vehicle_override;
  std::vector<ConfigOverride> overrides;  ///< --set / --seed (flight_sw must be given the same)
  std::string link_spec;
  bool realtime = false;
  std::string out_dir;
  double peer_timeout_s = 2.0;       ///< no valid command for this long: link lost, run invalid
  double handshake_timeout_s = 20.0;
  double linger_s = 0.5;             ///< keep simulating after the engine is off (as the FES)
  bool write_mat = false;            ///< also logs.mat (MAT v5) beside log.csv
  std::string record_link_path;      ///< --record-link: raw received bytes (link/link_recording.hpp)
};

/// Exit codes: 0 run complete, 2 bad input (file, option, port, schema mismatch), 3 run invalid.
[[nodiscard]] int RunSvfVehicle(const SvfVehicleConfig& config);

}  // namespace fsvf::vsim
