#pragma once
// The flight_sw process: wiring of the flight software core, the solver, the link and the logs.
// One place builds every component and connects outputs to inputs (a data-flow change is one diff).
#include <string>
#include <vector>

#include "common/config/config_node.hpp"

namespace fsvf::app {

struct FlightSwAppConfig {
  std::string mission_path;
  std::string vehicle_override;
  std::vector<ConfigOverride> overrides;  ///< --set / --seed (the simulator must be given the same)
  std::string link_spec;          ///< udp://..., serial:/dev/ttyX@BAUD, pty:/dev/pts/N
  bool realtime = false;          ///< false: lockstep (time from the frames, plans awaited)
  std::string out_dir;
  double peer_timeout_s = 2.0;    ///< no valid frame for this long: link lost, run invalid
  double handshake_timeout_s = 20.0;
  /// Facility fault injection (SVF tests): announce a SensorFrame layout hash that differs from the
  /// compiled one, as a flight_sw built from other message definitions would.
  bool inject_schema_mismatch = false;
  bool write_mat = false;         ///< also logs.mat (MAT v5) beside the CSV logs
  std::string record_link_path;   ///< --record-link: raw received bytes (link/link_recording.hpp)
  /// --replay: feed this recording (a flight_sw --record-link file) in place of the link, lockstep
  /// only; the commands go nowhere, the run folder is written as for a live run.
  std::string replay_path;
  /// --progress: a line a second of the run (time, mode, height and distance to the pad, speed, plan)
  /// written to this file (scripts/svf gives its terminal); empty: none.
  std::string progress_path;
};

/// Exit codes: 0 run complete, 2 bad input (file, option, port, schema mismatch), 3 run invalid
/// (link lost, peer killed).
[[nodiscard]] int RunFlightSwApp(const FlightSwAppConfig& config);

}  // namespace fsvf::app
