#include "facility/mission/mission_file.hpp"

namespace fsvf::facility {

MissionFile LoadMissionFile(const std::string& mission_path, const std::string& vehicle_override,
                            const std::vector<ConfigOverride>& overrides) {
  MissionFile m;
  m.path = mission_path;
  m.sim = LoadSimMission(mission_path, vehicle_override, overrides);
  m.fsw = fsw::ParseMissionFlightSw(m.sim.mission_root, m.sim.mission.header);
  if (m.sim.mission_root.Has("pass_criteria")) {
    ConfigNode c = m.sim.mission_root.Child("pass_criteria");
    m.criteria = ParsePassCriteria(c);
  } else {
    m.sim.mission_root.Fail("pass_criteria", "missing required key (every mission states its expected outcome)");
  }
  if (fsw::FindPad(m.fsw.targets.pads, m.criteria.landing_pad) < 0) {
    ConfigNode c = m.sim.mission_root.Child("pass_criteria");
    c.Fail("landing_pad", "no pad named '" + m.criteria.landing_pad + "' in pads");
  }
  return m;
}

run::RunRecord NewRecord(const MissionFile& m, run::RunKind kind, const std::string& producer) {
  run::RunRecord r;
  r.kind = kind;
  r.producer = producer;
  r.mission = m.sim.mission.header.name;
  r.expected_outcome = m.sim.mission.header.expected_outcome;
  r.provenance = run::MakeProvenance(m.path, m.sim.mission.header.vehicle_path, m.sim.mission.header.seed,
                                     run::OverrideOrigins(m.sim.mission_root.Overrides()));
  return r;
}

}  // namespace fsvf::facility
