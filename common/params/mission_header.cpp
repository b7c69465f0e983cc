#include "common/params/mission_header.hpp"

#include <cmath>
#include <filesystem>

#include "common/params/vehicle_loader.hpp"

namespace fsvf {

const Pad* MissionHeader::FindPad(const std::string& pad_name) const {
  const int i = PadIndex(pad_name);
  return i < 0 ? nullptr : &pads[static_cast<std::size_t>(i)];
}

int MissionHeader::PadIndex(const std::string& pad_name) const {
  for (std::size_t i = 0; i < pads.size(); ++i) {
    if (pads[i].name == pad_name) return static_cast<int>(i);
  }
  return -1;
}

MissionHeader ParseMissionHeader(ConfigNode& root, const std::string& mission_path) {
  MissionHeader h;
  h.name = root.String("name");
  h.description = root.String("description", "");
  h.expected_outcome = root.String("expected_outcome", "");
  const std::string vehicle_rel = root.String("vehicle");
  const std::filesystem::path dir = std::filesystem::path(mission_path).parent_path();
  h.vehicle_path = (dir / vehicle_rel).lexically_normal().string();
  if (!std::filesystem::is_regular_file(h.vehicle_path)) {
    root.Fail("vehicle", "cannot open '" + h.vehicle_path + "' (path relative to the mission file)");
  }
  h.duration_s = root.Number("duration_s", Range{0.0, 1.0e6, true, false});
  h.seed = static_cast<std::uint64_t>(root.Integer("seed", 1, Range::Between(0, 2.0e9)));
  h.gnc_rate_hz = root.Number("gnc_rate_hz", 100.0, Range::Between(1.0, 10000.0));
  const double period_ns = 1e9 / h.gnc_rate_hz;
  if (period_ns != std::round(period_ns)) {
    root.Fail("gnc_rate_hz", "the period 1e9 / rate must be a whole number of ns");
  }
  h.period_ns = PeriodNs(h.gnc_rate_hz);
  for (ConfigNode& pad : root.List("pads")) {
    Pad p;
    p.name = pad.String("name");
    if (h.FindPad(p.name) != nullptr) pad.Fail("name", "duplicate pad name '" + p.name + "'");
    p.r_I_m = pad.Vector3("r_I_m");
    if (p.r_I_m[0] != 0.0) pad.Fail("r_I_m", "pads lie on flat ground: Up component must be 0");
    pad.Finish();
    h.pads.push_back(p);
  }
  if (h.pads.empty()) h.pads.push_back(Pad{"takeoff", Vec3::Zero()});
  return h;
}

MissionDocument LoadMissionDocument(const std::string& mission_path, const std::string& vehicle_override,
                                    const std::vector<ConfigOverride>& overrides) {
  MissionDocument d;
  d.path = mission_path;
  d.root = ConfigNode::LoadFile(mission_path, overrides);
  d.header = ParseMissionHeader(d.root, mission_path);
  if (!vehicle_override.empty()) d.header.vehicle_path = vehicle_override;
  d.vehicle_root = ConfigNode::LoadFile(d.header.vehicle_path);
  d.vehicle = LoadVehicle(d.vehicle_root);
  return d;
}

}  // namespace fsvf
