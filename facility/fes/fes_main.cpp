// fes: flies a mission with the vehicle simulator and the flight software in one process.
//   fes --mission config/missions/fig9a_nominal_3d.yaml --out out/fig9a
// Exit codes (docs/exit_codes.md): 0 pass, 1 verdict fail, 2 bad input or usage (an --out that
// cannot be a run folder included), 3 facility fault (output I/O during the run).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/config_overrides.hpp"
#include "common/cli/validators.hpp"
#include "common/mat/log_mat.hpp"
#include "common/config/config_node.hpp"
#include "common/run/run_folder.hpp"
#include "facility/fes/fes_runner.hpp"

int main(int argc, char** argv) {
  CLI::App app{"FES: vehicle simulator + flight software in one process, deterministic"};
  fsvf::ShowDefaults(app);
  std::string mission, out, vehicle;
  bool no_plot = false, mat = false;
  app.add_option("--mission", mission, "mission file (config/missions/*.yaml)");
  app.add_option("--out", out, "run folder to write (log.csv, summary.json, ...)");
  app.add_option("--vehicle", vehicle, "vehicle file overriding the mission's");
  app.add_flag("--no-plot", no_plot, "do not draw trajectory.png and timeseries.png");
  app.add_flag("--mat", mat, "also write the logs as logs.mat (MAT v5: one struct per log, with units)");
  fsvf::OverrideOptions overrides(app);
  double deadline_s = fsvf::facility::FesOptions{}.solver_deadline_s;
  app.add_option("--solver-deadline-s", deadline_s,
                 "wall-clock solver deadline overriding the mission's guidance.deadline_s "
                 "(<= 0: keep the mission's; the default keeps runs independent of machine load)")
      ->check(fsvf::cli::Finite());
  fsvf::AddVersionFlag(app, "fes");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  if (mission.empty() || out.empty()) {
    std::cerr << "fes: --mission and --out are required (see --help)\n";
    return 2;
  }
  if (const auto code = fsvf::run::PrepareRunFolderOption("--out", out, "fes", {mission, vehicle})) return *code;
  fsvf::facility::MissionFile m;
  try {
    m = fsvf::facility::LoadMissionFile(mission, vehicle, overrides.Overrides());
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << mission << ": " << e.what() << '\n';
    return 2;
  }
  try {
    fsvf::facility::FesOptions opt;
    opt.out_dir = out;
    opt.plot = !no_plot;
    opt.solver_deadline_s = deadline_s;
    const fsvf::facility::FesResult r = fsvf::facility::RunFes(m, opt);
    if (mat) (void)fsvf::mat::WriteRunLogsMat(out);
    std::printf("%s\n", fsvf::facility::OneLineSummary(r.record).c_str());
    if (r.record.verdict) {
      for (const auto& f : r.record.verdict->failures) std::printf("  - %s\n", f.c_str());
    }
    std::string written;  // what is there: no plot names after --no-plot, plot.err only when a plot failed
    for (const char* f : {"summary.json", "log.csv", "flight_log.csv", "events.csv", "trajectory.png",
                          "timeseries.png", "logs.mat", "plot.err"}) {
      if (std::filesystem::exists(std::filesystem::path(out) / f)) written += (written.empty() ? "" : ", ") + std::string(f);
    }
    std::printf("run folder: %s (%s)\n", out.c_str(), written.c_str());
    return fsvf::run::ExitCode(r.record);
  } catch (const std::exception& e) {
    std::cerr << "fes: " << e.what() << '\n';
    return 3;
  }
}
