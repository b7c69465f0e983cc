#pragma once
// The header of a mission file, shared by every reader (simulator, flight software, facility) and
// parsed once: name, seed, duration, G&C rate, pads and the vehicle file. Each part of the file has
// one owner: this header here, the simulator's part in vehicle_sim/ (sim_mission.hpp), the flight
// software's `flight_sw:` section in flight_sw/config/, `pass_criteria:` in facility/verdict/.
#include <cstdint>
#include <string>
#include <vector>

#include "common/config/config_node.hpp"
#include "common/math/types.hpp"
#include "common/params/vehicle_params.hpp"
#include "common/time/time.hpp"

namespace fsvf {

/// A landing pad on flat ground.
struct Pad {
  std::string name;            ///< e.g. takeoff, landing, abort_1
  Vec3 r_I_m = Vec3::Zero();   ///< pad position in I (Up component 0)
};
using PadParams = Pad;

struct MissionHeader {
  std::string name = "unnamed";
  std::string description;
  std::string expected_outcome;
  std::string vehicle_path;     ///< resolved (relative to the mission file's directory)
  double duration_s = 10.0;
  std::uint64_t seed = 1;       ///< sensors and turbulence draw from seeds derived from it
  double gnc_rate_hz = 100.0;
  TimeNs period_ns = 10'000'000;  ///< 1e9 / gnc_rate_hz, a whole number of ns
  std::vector<Pad> pads;        ///< pads[0] is the takeoff pad (default: one at the origin)

  [[nodiscard]] const Pad* FindPad(const std::string& pad_name) const;
  /// Index of the pad named `pad_name`, -1 if none.
  [[nodiscard]] int PadIndex(const std::string& pad_name) const;
};

/// Reads the header keys of a mission file's root; the other keys are left to their owners.
[[nodiscard]] MissionHeader ParseMissionHeader(ConfigNode& root, const std::string& mission_path);

/// A mission file with its header parsed and its vehicle file loaded; the parts are parsed from
/// `root` by their owners.
struct MissionDocument {
  std::string path;
  ConfigNode root;           ///< the mission file, overrides applied
  MissionHeader header;
  VehicleParams vehicle;
  ConfigNode vehicle_root;   ///< for vehicle.resolved.yaml
};

/// Loads a mission file (with command-line overrides) and its vehicle file (or `vehicle_override`).
/// Throws ConfigError "file:line:col: key: reason" (or naming the override).
[[nodiscard]] MissionDocument LoadMissionDocument(const std::string& mission_path,
                                                  const std::string& vehicle_override = "",
                                                  const std::vector<ConfigOverride>& overrides = {});

}  // namespace fsvf
