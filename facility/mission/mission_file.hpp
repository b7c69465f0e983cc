#pragma once
// A mission file as the facility reads it: every part validated (the simulator's, the flight
// software's, the pass criteria), for the FES, the SVF verdict and campaigns.
#include <string>

#include "vehicle_sim/sim_mission.hpp"
#include "common/run/run_record.hpp"
#include "facility/verdict/pass_criteria.hpp"
#include "flight_sw/config/flight_sw_params.hpp"

namespace fsvf::facility {

struct MissionFile {
  std::string path;
  LoadedMission sim;
  fsw::FlightSwParams fsw;
  PassCriteria criteria;
};

/// Loads and validates everything (throws ConfigError "file:line:col: key: reason").
[[nodiscard]] MissionFile LoadMissionFile(const std::string& mission_path,
                                          const std::string& vehicle_override = "",
                                          const std::vector<ConfigOverride>& overrides = {});

/// The record's header for a run of this mission: kind, producer, mission, provenance.
[[nodiscard]] run::RunRecord NewRecord(const MissionFile& m, run::RunKind kind, const std::string& producer);

}  // namespace fsvf::facility
