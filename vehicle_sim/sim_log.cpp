#include "vehicle_sim/sim_log.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/math/types.hpp"

namespace fsvf::vsim {

std::string SimLog::Header() {
  return "t {s},step {-},mass {kg},r_up {m},r_east {m},r_north {m},v_up {m/s},v_east {m/s},v_north {m/s},"
         "q0 {-},q1 {-},q2 {-},q3 {-},w_x {rad/s},w_y {rad/s},w_z {rad/s},"
         "thrust_gross {N},thrust {N},vane_pitch {deg},vane_yaw {deg},vane_roll {deg},"
         "cmd_thrust {N},cmd_vane_pitch {deg},cmd_vane_yaw {deg},cmd_vane_roll {deg},cmd_mode {-},"
         "wind_up {m/s},wind_east {m/s},wind_north {m/s},tilt {deg},engine_state {-},on_ground {-},"
         "thrust_min_avail {N},thrust_max_avail {N},vane_max_avail {deg},efficiency {-},"
         "fuel_used {kg},density {kg/m^3},cmd_step {-}";
}

namespace {
// What the integer codes of log.csv mean, beside it (log.codes.json). cmd_mode is the flight
// software's mode: its names are the flight software's (flight_log.codes.json).
void WriteCodes(const std::string& csv_path) {
  const std::string path = csv_path.size() > 4 && csv_path.ends_with(".csv")
                               ? csv_path.substr(0, csv_path.size() - 4) + ".codes.json"
                               : csv_path + ".codes.json";
  nlohmann::json state = nlohmann::json::object();
  for (int e = 0; e <= 3; ++e) state[std::to_string(e)] = msg::EngineStateName(static_cast<msg::EngineState>(e));
  const nlohmann::json j = {
      {"describes", {"log.csv"}},
      {"columns", {{"engine_state {-}", "engine_state"}, {"on_ground {-}", "on_ground"},
                   {"cmd_mode {-}", "mode of flight_log.codes.json (the flight software's modes)"}}},
      {"engine_state", state},
      {"on_ground", {{"0", "airborne"}, {"1", "on the ground"}}}};
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error(path + ": cannot open for writing");
  const std::string text = j.dump(1) + "\n";
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": write failed");
}
}  // namespace

SimLog::SimLog(const std::string& path) {
  WriteCodes(path);  // first: a throw here leaves no open file behind
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error(path + ": cannot open for writing");
  const std::string h = Header() + "\n";
  std::fputs(h.c_str(), file_);
  line_.reserve(1024);
}

SimLog::~SimLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void SimLog::Write(const TruthState& t, const msg::ActuatorCommand& c, std::uint32_t step) {
  line_.clear();
  auto out = std::back_inserter(line_);
  fmt::format_to(out, "{},{},{},{},{},{},{},{},{},", NsToSeconds(t.t_ns), step, t.mass_kg, t.r_I_m[0],
                 t.r_I_m[1], t.r_I_m[2], t.v_I_mps[0], t.v_I_mps[1], t.v_I_mps[2]);
  fmt::format_to(out, "{},{},{},{},{},{},{},", t.q_BI[0], t.q_BI[1], t.q_BI[2], t.q_BI[3],
                 t.w_B_radps[0], t.w_B_radps[1], t.w_B_radps[2]);
  fmt::format_to(out, "{},{},{},{},{},", t.thrust_gross_N, t.thrust_N, t.vane_rad[0] * kRadToDeg,
                 t.vane_rad[1] * kRadToDeg, t.vane_rad[2] * kRadToDeg);
  fmt::format_to(out, "{},{},{},{},{},", c.thrust_cmd_N, c.vane_pitch_rad * kRadToDeg,
                 c.vane_yaw_rad * kRadToDeg, c.vane_roll_rad * kRadToDeg, static_cast<int>(c.mode));
  fmt::format_to(out, "{},{},{},{},{},{},", t.wind_I_mps[0], t.wind_I_mps[1], t.wind_I_mps[2],
                 t.tilt_rad * kRadToDeg, static_cast<int>(t.engine_state), t.on_ground ? 1 : 0);
  fmt::format_to(out, "{},{},{},{},{},{},{}\n", t.thrust_min_avail_N, t.thrust_max_avail_N,
                 t.vane_max_avail_rad * kRadToDeg, t.efficiency, t.fuel_used_kg, t.density_kgpm3, c.step);
  std::fwrite(line_.data(), 1, line_.size(), file_);
  ++rows_;
}

void SimLog::Flush() { std::fflush(file_); }

}  // namespace fsvf::vsim
