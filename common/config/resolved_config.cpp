#include "common/config/resolved_config.hpp"

#include <fstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace fsvf {
namespace {

// A comment line must stay one line whatever a path or an override holds.
std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

std::string Header(const std::string& what, const ConfigNode& mission_root, const ConfigNode& vehicle_root,
                   const ResolvedProvenance& p) {
  // Appends only: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string chains.
  std::string h;
  const auto line = [&h](const char* key, const std::string& value) {
    h.append("# ").append(key).append(OneLine(value)).append("\n");
  };
  line("", what);
  line("version: ", FSVF_VERSION);
  line("git_revision: ", FSVF_GIT_REVISION);
  line("mission_file: ", mission_root.File());
  line("vehicle_file: ", vehicle_root.File());
  if (!p.seeds.empty()) {
    std::string seeds;
    for (const auto& [name, seed] : p.seeds) {
      if (!seeds.empty()) seeds.append(", ");
      seeds.append(name).append(" ").append(std::to_string(seed));
    }
    line("seeds: ", seeds);
  }
  std::string overrides;
  for (const ConfigOverride& o : mission_root.Overrides()) {
    if (!overrides.empty()) overrides.append(" ");
    overrides.append(o.origin);
  }
  line("overrides: ", overrides.empty() ? std::string("none") : overrides);
  return h;
}

std::string Emit(const YAML::Node& tree) {
  YAML::Emitter out;
  out << tree;
  if (!out.good()) throw std::runtime_error("config.resolved.yaml: YAML emitter: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path.string() + ": cannot open for writing");
  f << text;
  if (!f) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace

std::string ResolvedMissionYaml(const ConfigNode& mission_root) {
  YAML::Node tree = mission_root.ResolvedFile();
  // The vehicle the run flew (the mission's or --vehicle), resolved, beside this file.
  tree["vehicle"] = kResolvedVehicleFile;
  return Emit(tree);
}

std::string ResolvedVehicleYaml(const ConfigNode& vehicle_root) { return Emit(vehicle_root.ResolvedFile()); }

std::string ResolvedMissionText(const ConfigNode& mission_root, const ConfigNode& vehicle_root,
                                const ResolvedProvenance& provenance) {
  return Header("Every value this run used (defaults included): a mission file that reruns it.",
                mission_root, vehicle_root, provenance) +
         ResolvedMissionYaml(mission_root);
}

std::string ResolvedVehicleText(const ConfigNode& mission_root, const ConfigNode& vehicle_root,
                                const ResolvedProvenance& provenance) {
  return Header(std::string("The vehicle the run of ") + kResolvedMissionFile + " used: a vehicle file.",
                mission_root, vehicle_root, provenance) +
         ResolvedVehicleYaml(vehicle_root);
}

void WriteResolvedMission(const std::filesystem::path& run_dir, const ConfigNode& mission_root,
                          const ConfigNode& vehicle_root, const ResolvedProvenance& provenance) {
  WriteFile(run_dir / kResolvedVehicleFile, ResolvedVehicleText(mission_root, vehicle_root, provenance));
  WriteFile(run_dir / kResolvedMissionFile, ResolvedMissionText(mission_root, vehicle_root, provenance));
}

}  // namespace fsvf
