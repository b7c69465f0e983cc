// fes: flies a mission with the vehicle simulator and the flight software in one process.
//   fes --mission config/missions/fig9a_nominal_3d.yaml --out out/fig9a
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/command_line.hpp"
#include "common/config/config_node.hpp"
#include "vehicle_sim/fes/fes_runner.hpp"

int main(int argc, char** argv) {
  CLI::App app{"FES: vehicle simulator + flight software in one process, deterministic"};
  std::string mission, out, vehicle;
  bool no_plot = false;
  app.add_option("--mission", mission, "mission file (config/missions/*.yaml)");
  app.add_option("--out", out, "run folder to write (log.csv, summary.json, ...)");
  app.add_option("--vehicle", vehicle, "vehicle file overriding the mission's");
  app.add_flag("--no-plot", no_plot, "do not draw trajectory.png");
  double deadline_s = fsvf::fes::FesOptions{}.solver_deadline_s;
  app.add_option("--solver-deadline-s", deadline_s,
                 "wall-clock solver deadline overriding the mission's guidance.deadline_s "
                 "(<= 0: keep the mission's; the default keeps runs independent of machine load)");
  fsvf::AddVersionFlag(app, "fes");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  if (mission.empty() || out.empty()) {
    std::cerr << "fes: --mission and --out are required (see --help)\n";
    return 2;
  }
  fsvf::fes::FesMission m;
  try {
    m = fsvf::fes::LoadFesMission(mission, vehicle);
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << mission << ": " << e.what() << '\n';
    return 2;
  }
  try {
    fsvf::fes::FesOptions opt;
    opt.out_dir = out;
    opt.plot = !no_plot;
    opt.solver_deadline_s = deadline_s;
    const auto r = fsvf::fes::RunFes(m, opt);
    std::printf("%s: %s  landing error %.3f m  vz %.3f m/s  tilt %.2f deg  fuel %.3f kg  "
                "%zu solves  realtime x%.0f\n",
                m.sim.mission.name.c_str(), r.verdict.pass ? "PASS" : "FAIL",
                r.facts.landing_error_m, r.facts.touchdown_vz_mps, r.facts.tilt_deg,
                r.summary.value("fuel_used_kg", 0.0), r.solves.size(), r.realtime_factor);
    for (const auto& f : r.verdict.failures) std::printf("  - %s\n", f.c_str());
    std::printf("run folder: %s (summary.json, log.csv, trajectory.png)\n", out.c_str());
    return r.verdict.pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "fes: " << e.what() << '\n';
    return 3;
  }
}
