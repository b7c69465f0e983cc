// vehicle_sim: runs a mission's open-loop command profile and writes the run folder
// (log.csv, summary.json, config.resolved.yaml). The SVF link mode arrives with issue 5.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/command_line.hpp"
#include "vehicle_sim/app/svf_loop.hpp"
#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"
#include "common/params/mission_params.hpp"
#include "vehicle_sim/open_loop.hpp"
#include "vehicle_sim/run_folder.hpp"
#include "vehicle_sim/sim_log.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace {

int Run(const std::string& mission_path, const std::string& out_dir, const std::string& vehicle) {
  using namespace fsvf;
  const LoadedMission loaded = LoadSimMission(mission_path, vehicle);
  const SimMissionParams& m = loaded.mission;
  if (!m.open_loop.present) {
    throw ConfigError(mission_path + ":1:1: open_loop: missing required key (vehicle_sim runs "
                      "open-loop profiles until the flight software link exists)");
  }
  std::filesystem::create_directories(out_dir);
  vsim::VehicleSimulator sim(loaded.vehicle, m);
  vsim::SimLog log(out_dir + "/log.csv");

  const TimeNs period = PeriodNs(m.gnc_rate_hz);
  const auto n_steps = static_cast<std::int64_t>(std::llround(m.duration_s * m.gnc_rate_hz));
  double max_height_m = 0.0;
  std::int64_t status_not_ok = 0;
  msg::ActuatorCommand cmd;
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < n_steps; ++k) {
    const TimeNs t = k * period;
    const msg::SensorFrame frame = sim.Sense();
    cmd = vsim::OpenLoopCommand(m.open_loop, t, frame.engine_state);
    cmd.step = frame.step;
    log.Write(sim.Truth(), cmd);
    if (sim.Advance(t + period, cmd) != vsim::StepStatus::kOk) ++status_not_ok;
    max_height_m = std::max(max_height_m, sim.Truth().r_I_m[0]);
  }
  log.Write(sim.Truth(), cmd);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  nlohmann::json s;
  s["mission"] = m.name;
  s["vehicle"] = loaded.vehicle.name;
  s["expected_outcome"] = m.expected_outcome;
  s["duration_s"] = NsToSeconds(sim.Now());
  s["steps"] = n_steps;
  s["seed"] = m.seed;
  s["git_revision"] = FSVF_GIT_REVISION;
  s["touchdown"] = sim.Touchdown() ? vsim::ToJson(*sim.Touchdown()) : nlohmann::json(nullptr);
  s["final_state"] = vsim::ToJson(sim.Truth());
  s["max_height_m"] = max_height_m;
  s["counters"] = vsim::ToJson(sim.Counters());
  s["steps_not_ok"] = status_not_ok;
  s["wall_s"] = wall_s;
  s["realtime_factor"] = wall_s > 0.0 ? NsToSeconds(sim.Now()) / wall_s : 0.0;
  std::ofstream(out_dir + "/summary.json") << s.dump(2) << "\n";
  vsim::WriteResolvedConfig(out_dir + "/config.resolved.yaml", loaded, mission_path);
  std::printf("%s: %.2f s simulated in %.3f s wall (x%.0f), touchdown: %s, output in %s\n",
              m.name.c_str(), NsToSeconds(sim.Now()), wall_s, s["realtime_factor"].get<double>(),
              sim.Touchdown() ? "yes" : "no", out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vehicle_sim: 6-DoF DTV vehicle/environment/sensor simulator (open-loop runs)"};
  std::string mission, out = "out/open_loop", vehicle;
  app.add_option("--mission", mission, "mission file (config/missions/*.yaml)")->required();
  app.add_option("--out", out, "run folder to write (log.csv, summary.json, config.resolved.yaml)");
  app.add_option("--vehicle", vehicle, "vehicle file overriding the mission's 'vehicle'");
  // SVF mode (issue 5): with --link the simulator talks to the flight_sw process.
  fsvf::vsim::SvfVehicleConfig svf;
  std::string mode = "lockstep";
  app.add_option("--link", svf.link_spec,
                 "SVF: udp://HOST:PORT[:REMOTE] | serial:/dev/ttyX@BAUD | pty | pty:/dev/pts/N");
  app.add_option("--mode", mode, "SVF: lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--peer-timeout-s", svf.peer_timeout_s, "SVF: link loss after this long without a command");
  app.add_option("--handshake-timeout-s", svf.handshake_timeout_s, "SVF: give up waiting for the peer");
  fsvf::AddVersionFlag(app, "vehicle_sim");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  try {
    if (!svf.link_spec.empty()) {
      svf.mission_path = mission;
      svf.vehicle_override = vehicle;
      svf.out_dir = out;
      svf.realtime = mode == "realtime";
      return fsvf::vsim::RunSvfVehicle(svf);
    }
    return Run(mission, out, vehicle);
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {  // parameters consistent per file but not together
    std::cerr << "vehicle_sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vehicle_sim: " << e.what() << "\n";
    return 1;
  }
}
