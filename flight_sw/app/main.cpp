// flight_sw: the on-board flight software as its own process, talking to vehicle_sim (or a real
// simulator box) over an RS232-framed link. Pointed at a real serial port it runs unchanged.
//   flight_sw --mission config/missions/fig9a_nominal_3d.yaml --link udp://127.0.0.1:47000 
//   (continued) --mode lockstep --out out/svf/fsw
#include <csignal>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/config_overrides.hpp"
#include "common/cli/validators.hpp"
#include "common/run/run_folder.hpp"
#include "flight_sw/app/topology.hpp"

int main(int argc, char** argv) {
  // A reader of --progress (a terminal, a pipe) that goes away must not end the flight: a write to
  // it fails (EPIPE) and the progress lines stop, nothing else.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"flight_sw: flight software process of the SVF"};
  fsvf::ShowDefaults(app);
  fsvf::app::FlightSwAppConfig cfg;
  std::string mode = "lockstep";
  app.add_option("--mission", cfg.mission_path, "mission file (the same one vehicle_sim reads)");
  app.add_option("--vehicle", cfg.vehicle_override, "vehicle file overriding the mission's");
  app.add_option("--link", cfg.link_spec,
                 "udp://HOST:PORT[:REMOTE] | serial:/dev/ttyX@BAUD | pty:/dev/pts/N");
  app.add_option("--mode", mode, "lockstep | realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--out", cfg.out_dir, "run folder (flight_log.csv, events.csv, summary.json)");
  app.add_option("--peer-timeout-s", cfg.peer_timeout_s, "link loss after this long without a valid frame")
      ->check(fsvf::cli::Positive());
  app.add_option("--handshake-timeout-s", cfg.handshake_timeout_s, "give up waiting for the peer")
      ->check(fsvf::cli::Positive());
  app.add_flag("--inject-schema-mismatch", cfg.inject_schema_mismatch,
               "facility test: announce a wrong SensorFrame layout hash (the peer must refuse)");
  app.add_option("--record-link", cfg.record_link_path,
                 "record every received byte with its time to FILE (docs/link.md)");
  app.add_option("--replay", cfg.replay_path,
                 "lockstep: feed a flight_sw --record-link FILE instead of --link (commands go nowhere)");
  app.add_flag("--mat", cfg.write_mat, "also write the logs as logs.mat (MAT v5, one struct per log)");
  app.add_option("--progress", cfg.progress_path,
                 "write a progress line a second (time, mode, height and distance to the pad, speed, plan) to FILE");
  fsvf::OverrideOptions overrides(app);
  fsvf::AddVersionFlag(app, "flight_sw");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  if (cfg.mission_path.empty() || (cfg.link_spec.empty() == cfg.replay_path.empty()) || cfg.out_dir.empty()) {
    std::cerr << "flight_sw: --mission, --out and one of --link or --replay are required (see --help)\n";
    return 2;
  }
  if (const auto code = fsvf::run::PrepareRunFolderOption("--out", cfg.out_dir, "flight_sw",
                                                          {cfg.mission_path, cfg.vehicle_override, cfg.replay_path}))
    return *code;
  cfg.realtime = mode == "realtime";
  cfg.overrides = overrides.Overrides();
  try {
    return fsvf::app::RunFlightSwApp(cfg);
  } catch (const std::exception& e) {
    std::cerr << "flight_sw: " << e.what() << '\n';
    return 3;
  }
}
