#include "vehicle_sim/run_folder.hpp"

#include <fstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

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
          {"liftoffs", c.liftoffs}};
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
                         const std::string& mission_path) {
  YAML::Node root(YAML::NodeType::Map);
  root["git_revision"] = FSVF_GIT_REVISION;
  root["version"] = FSVF_VERSION;
  root["mission_file"] = mission_path;
  root["vehicle_file"] = loaded.mission.vehicle_path;
  YAML::Node seeds(YAML::NodeType::Map);
  seeds["mission"] = loaded.mission.seed;
  seeds["sensors"] = SensorSeed(loaded.mission.seed);
  seeds["turbulence"] = TurbulenceSeed(loaded.mission.seed);
  root["seeds"] = seeds;
  root["vehicle"] = loaded.vehicle_root.Resolved();
  root["mission"] = loaded.mission_root.Resolved();
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << out.c_str() << "\n";
}

}  // namespace fsvf::vsim
