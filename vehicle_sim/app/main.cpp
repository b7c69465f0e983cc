// vehicle_sim: the vehicle simulator process. With --link it is the SVF's real-time (or lockstep)
// simulator talking to the flight_sw process; without, it flies the mission's open-loop command
// profile. Either way it writes a run folder (log.csv, summary.json, config.resolved.yaml).
// Exit codes: 0 ok, 2 bad input or usage, 3 invalid run (link lost, peer gone) or output I/O fault.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/config_overrides.hpp"
#include "common/cli/validators.hpp"
#include "common/run/run_folder.hpp"
#include "common/mat/log_mat.hpp"
#include "vehicle_sim/app/svf_loop.hpp"
#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"
#include "vehicle_sim/sim_mission.hpp"
#include "vehicle_sim/open_loop.hpp"
#include "vehicle_sim/sim_run_outputs.hpp"
#include "common/run/run_record.hpp"
#include "vehicle_sim/sim_log.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace {

int Run(const std::string& mission_path, const std::string& out_dir, const std::string& vehicle,
        const std::vector<fsvf::ConfigOverride>& overrides, bool write_mat) {
  using namespace fsvf;
  const LoadedMission loaded = LoadSimMission(mission_path, vehicle, overrides);
  const SimMissionParams& m = loaded.mission;
  if (!m.open_loop.present) {
    throw ConfigError(mission_path + ":1:1: open_loop: missing required key (vehicle_sim runs "
                      "open-loop profiles until the flight software link exists)");
  }
  std::filesystem::create_directories(out_dir);
  vsim::VehicleSimulator sim(loaded.vehicle, m);
  vsim::SimLog log(out_dir + "/log.csv");

  const TimeNs period = m.header.period_ns;
  const auto n_steps = static_cast<std::int64_t>(std::llround(m.header.duration_s * m.header.gnc_rate_hz));
  vsim::SimFactsTracker facts(sim.Truth());
  std::int64_t status_not_ok = 0;
  msg::ActuatorCommand cmd;
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < n_steps; ++k) {
    const TimeNs t = k * period;
    const msg::SensorFrame frame = sim.Sense();
    cmd = vsim::OpenLoopCommand(m.open_loop, t, frame.engine_state);
    cmd.step = frame.step;
    log.Write(sim.Truth(), cmd, static_cast<std::uint32_t>(k));
    if (sim.Advance(t + period, cmd) != vsim::StepStatus::kOk) ++status_not_ok;
    facts.Update(sim.Truth());
  }
  log.Write(sim.Truth(), cmd, static_cast<std::uint32_t>(n_steps));
  log.Flush();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  run::RunRecord record;
  record.kind = run::RunKind::kOpenLoop;
  record.producer = "vehicle_sim";
  record.mission = m.header.name;
  record.expected_outcome = m.header.expected_outcome;
  record.provenance = run::MakeProvenance(mission_path, m.header.vehicle_path, m.header.seed,
                                          run::OverrideOrigins(overrides));
  vsim::AddSimOutputs(sim, facts, record);
  record.wall_time_s = wall_s;
  record.realtime_factor = wall_s > 0.0 ? NsToSeconds(sim.Now()) / wall_s : 0.0;
  record.details["vehicle"] = loaded.vehicle.name;
  record.details["steps"] = n_steps;
  record.details["steps_not_ok"] = status_not_ok;
  record.details["final_state"] = vsim::ToJson(sim.Truth());
  run::WriteSummary(out_dir, record);
  vsim::WriteResolvedConfig(out_dir, loaded);
  if (write_mat) (void)mat::WriteRunLogsMat(out_dir);
  std::printf("%s: %.2f s simulated in %.3f s wall (x%.0f), touchdown: %s, output in %s\n",
              m.header.name.c_str(), NsToSeconds(sim.Now()), wall_s, *record.realtime_factor,
              sim.Touchdown() ? "yes" : "no", out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vehicle_sim: 6-DoF DTV vehicle/environment/sensor simulator (open-loop runs)"};
  fsvf::ShowDefaults(app);
  std::string mission, out = "out/open_loop", vehicle;
  app.add_option("--mission", mission, "mission file (config/missions/*.yaml)")->required();
  app.add_option("--out", out, "run folder to write (log.csv, summary.json, config.resolved.yaml)");
  app.add_option("--vehicle", vehicle, "vehicle file overriding the mission's 'vehicle'");
  // SVF mode: with --link the simulator talks to the flight_sw process.
  fsvf::vsim::SvfVehicleConfig svf;
  std::string mode = "lockstep";
  app.add_option("--link", svf.link_spec,
                 "SVF: udp://HOST:PORT[:REMOTE] | serial:/dev/ttyX@BAUD | pty | pty:/dev/pts/N");
  app.add_option("--mode", mode, "SVF: lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--peer-timeout-s", svf.peer_timeout_s, "SVF: link loss after this long without a command")
      ->check(fsvf::cli::Positive());
  app.add_option("--handshake-timeout-s", svf.handshake_timeout_s, "SVF: give up waiting for the peer")
      ->check(fsvf::cli::Positive());
  app.add_option("--record-link", svf.record_link_path,
                 "SVF: record every received byte with its time to FILE (docs/link.md)");
  bool mat = false;
  app.add_flag("--mat", mat, "also write the logs as logs.mat (MAT v5, one struct per log, with units)");
  fsvf::OverrideOptions overrides(app);
  fsvf::AddVersionFlag(app, "vehicle_sim");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  if (const auto code = fsvf::run::PrepareRunFolderOption("--out", out, "vehicle_sim", {mission, vehicle})) return *code;
  try {
    if (!svf.link_spec.empty()) {
      svf.mission_path = mission;
      svf.vehicle_override = vehicle;
      svf.out_dir = out;
      svf.realtime = mode == "realtime";
      svf.overrides = overrides.Overrides();
      svf.write_mat = mat;
      return fsvf::vsim::RunSvfVehicle(svf);
    }
    return Run(mission, out, vehicle, overrides.Overrides(), mat);
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {  // parameters consistent per file but not together
    std::cerr << "vehicle_sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // output I/O: a facility fault, not a verdict
    std::cerr << "vehicle_sim: " << e.what() << "\n";
    return 3;
  }
}
