// fes_bench: flies a mission (default Figure 9a) N times in the FES and writes JSON with the median
// realtime factor (wall and thread CPU), the median wall time and the split simulator / flight
// software / solver. One core: the FES is single-threaded (the solver runs synchronously).
//   fes_bench [--mission config/missions/fig9a_nominal_3d.yaml] [--count 5] [--out out/bench/fes.json]
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "common/cli/config_overrides.hpp"
#include "common/config/config_node.hpp"
#include "facility/fes/fes_runner.hpp"

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fes_bench: FES timing of a mission flown N times (JSON)"};
  fsvf::ShowDefaults(app);
  std::string mission = std::string(FSVF_SOURCE_DIR) + "/config/missions/fig9a_nominal_3d.yaml";
  std::string out = "out/bench/fes.json";
  int count = 5;
  app.add_option("--mission", mission, "mission file");
  app.add_option("--count", count, "number of runs (median reported)")->check(CLI::Range(1, 1000));
  app.add_option("--out", out, "JSON file to write (also printed)")->check(fsvf::cli::WritableFile());
  fsvf::OverrideOptions overrides(app);
  fsvf::AddVersionFlag(app, "fes_bench");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  fsvf::facility::MissionFile m;
  try {
    m = fsvf::facility::LoadMissionFile(mission, "", overrides.Overrides());
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 2;
  }
  std::vector<double> rtf, rtf_cpu, wall, cpu, sim_s, fsw_s, solver_s, solve_ms_total;
  nlohmann::json runs = nlohmann::json::array();
  bool all_pass = true;
  std::string digest;
  double sim_time_s = 0;
  bool digests_equal = true;
  for (int i = 0; i < count; ++i) {
    fsvf::facility::FesOptions opt;  // nothing written: the bench times the flight, not the disk
    const fsvf::facility::FesResult r = fsvf::facility::RunFes(m, opt);
    rtf.push_back(r.realtime_factor);
    rtf_cpu.push_back(r.realtime_factor_cpu);
    wall.push_back(r.wall_time_s);
    cpu.push_back(r.cpu_time_s);
    sim_s.push_back(r.sim_wall_s);
    fsw_s.push_back(r.fsw_wall_s);
    solver_s.push_back(r.solver_wall_s);
    double ms = 0;
    for (const auto& s : r.solves) ms += s.solve_ms;
    solve_ms_total.push_back(ms);
    all_pass = all_pass && r.Pass();
    if (i == 0) digest = r.CommandDigest();
    sim_time_s = r.sim_time_s;
    digests_equal = digests_equal && digest == r.CommandDigest();
    runs.push_back({{"realtime_factor", r.realtime_factor},
                    {"realtime_factor_cpu", r.realtime_factor_cpu},
                    {"wall_s", r.wall_time_s},
                    {"cpu_s", r.cpu_time_s},
                    {"simulator_s", r.sim_wall_s},
                    {"flight_software_s", r.fsw_wall_s},
                    {"solver_s", r.solver_wall_s},
                    {"solves", r.solves.size()},
                    {"pass", r.Pass()}});
  }
  const double med_wall = Median(wall);
  nlohmann::json j;
  j["mission"] = m.sim.mission.header.name;
  j["count"] = count;
  j["sim_time_s"] = sim_time_s;
  j["median_realtime_factor"] = Median(rtf);
  j["median_realtime_factor_cpu"] = Median(rtf_cpu);
  j["median_wall_s"] = med_wall;
  j["median_cpu_s"] = Median(cpu);
  j["median_split_s"] = {{"simulator", Median(sim_s)},
                         {"flight_software", Median(fsw_s)},
                         {"solver", Median(solver_s)}};
  j["median_split_fraction_of_wall"] = {
      {"simulator", med_wall > 0 ? Median(sim_s) / med_wall : 0.0},
      {"flight_software", med_wall > 0 ? Median(fsw_s) / med_wall : 0.0},
      {"solver", med_wall > 0 ? Median(solver_s) / med_wall : 0.0}};
  j["median_solve_ms_total"] = Median(solve_ms_total);
  j["all_pass"] = all_pass;
  j["digests_equal"] = digests_equal;
  j["command_digest"] = digest;
  j["goal_realtime_factor"] = 300;
  j["runs"] = runs;
  j["git_revision"] = FSVF_GIT_REVISION;
  j["note"] = "wall-clock figures depend on the machine load; realtime_factor_cpu counts this thread's CPU time only";
  const std::string text = j.dump(2);
  std::cout << text << '\n';
  if (!out.empty()) {
    const std::filesystem::path p(out);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    std::ofstream f(p);
    f << text << '\n';
    if (!f) {
      std::cerr << out << ": write failed\n";
      return 3;
    }
  }
  return 0;
}
