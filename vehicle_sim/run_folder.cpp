#include "vehicle_sim/run_folder.hpp"

#include <filesystem>

#include "common/config/resolved_config.hpp"

namespace fsvf::vsim {
namespace {
nlohmann::json Vec(const Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }
}  // namespace

nlohmann::json ToJson(const SimCounters& c) {
  return {{"advances", c.advances},
          {"rhs_evals", c.rhs_evals},
          {"cvode_steps", c.cvode_steps},
          {"reinits", c.reinits},
          {"reinits_skipped", c.reinits_skipped},
          {"error_test_failures", c.error_test_failures},
          {"root_events", c.root_events},
          {"integration_failures", c.integration_failures},
          {"rk4_fallback_steps", c.rk4_fallback_steps},
          {"invalid_commands", c.invalid_commands},
          {"invalid_times", c.invalid_times},
          {"faults_applied", c.faults_applied},
          {"touchdowns", c.touchdowns},
          {"liftoffs", c.liftoffs},
          {"missed_touchdowns", c.missed_touchdowns}};
}

nlohmann::json ToJson(const TouchdownRecord& td) {
  return {{"t_s", td.t_s},
          {"r_I_m", Vec(td.r_I_m)},
          {"v_I_mps", Vec(td.v_I_mps)},
          {"vertical_speed_mps", td.vertical_speed_mps},
          {"tilt_deg", td.tilt_rad * kRadToDeg},
          {"rate_norm_degps", td.rate_norm_radps * kRadToDeg},
          {"fuel_used_kg", td.fuel_used_kg},
          {"mass_kg", td.mass_kg},
          {"pad", td.pad_name},
          {"pad_error_I_m", Vec(td.pad_error_I_m)},
          {"position_error_m", td.position_error_m}};
}

nlohmann::json ToJson(const TruthState& t) {
  return {{"t_s", NsToSeconds(t.t_ns)},
          {"mass_kg", t.mass_kg},
          {"r_I_m", Vec(t.r_I_m)},
          {"v_I_mps", Vec(t.v_I_mps)},
          {"q_BI", nlohmann::json::array({t.q_BI[0], t.q_BI[1], t.q_BI[2], t.q_BI[3]})},
          {"w_B_radps", Vec(t.w_B_radps)},
          {"thrust_N", t.thrust_N},
          {"tilt_deg", t.tilt_rad * kRadToDeg},
          {"engine_state", static_cast<int>(t.engine_state)},
          {"on_ground", t.on_ground},
          {"fuel_used_kg", t.fuel_used_kg}};
}

void WriteResolvedConfig(const std::string& path, const LoadedMission& loaded,
                         const std::string& /*mission_path*/) {
  // The files come from the trees (ConfigNode::File()); `path` fixes the run folder.
  ResolvedProvenance p;
  p.seeds = {{"mission", loaded.mission.header.seed},
             {"sensors", SensorSeed(loaded.mission.header.seed)},
             {"turbulence", TurbulenceSeed(loaded.mission.header.seed)}};
  WriteResolvedMission(std::filesystem::path(path).parent_path(), loaded.mission_root,
                       loaded.vehicle_root, p);
}

}  // namespace fsvf::vsim
