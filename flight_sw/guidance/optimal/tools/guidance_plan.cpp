// guidance_plan: solve one optimal-guidance problem from a YAML file and print the result.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/cli/command_line.hpp"
#include "flight_sw/guidance/optimal/tools/problem_yaml.hpp"
#include "flight_sw/guidance/optimal/tools/result_json.hpp"

int main(int argc, char** argv) {
  using namespace fsvf::guidance;
  CLI::App cli{"Solve one optimal-guidance problem (reference Problem 1 / eq. 32) with Ipopt"};
  fsvf::ShowDefaults(cli);
  std::string problem_file;
  bool json = false;
  cli.add_option("--problem", problem_file, "problem YAML file (see config/guidance/)");
  cli.add_flag("--json", json, "print the result as JSON");
  fsvf::AddVersionFlag(cli, "guidance_plan");
  if (const auto code = fsvf::ParseCommandLine(cli, argc, argv)) return *code;
  if (problem_file.empty()) {
    std::fprintf(stderr, "guidance_plan: --problem FILE.yaml is required\n");
    return 2;
  }
  try {
    const GuidanceCase c = LoadGuidanceCase(problem_file);
    OptimalGuidance guidance(c.solver);
    const SolveResult r = guidance.Solve(c.problem);
    if (json) {
      nlohmann::json j = ToJson(r);
      j["name"] = c.name;
      j["problem_file"] = problem_file;
      j["nodes"] = c.solver.nodes;
      j["kkt_solver"] = c.solver.kkt_solver == KktSolver::kMumps ? "mumps" : "stage";
      std::cout << j.dump(1) << "\n";
    } else {
      std::printf("%s: status %s, kind %s, tf %.3f s, fuel %.4f kg, %d iterations (%d solves), %.2f ms, "
                  "max violation %.2e, landing error %.3f m, KKT %s%s%s\n",
                  c.name.c_str(), ToString(r.status), ToString(r.kind), r.tf_s, r.fuel_kg, r.iterations,
                  r.solves, r.solve_ms, r.max_violation, r.landing_error_m,
                  c.solver.kkt_solver == KktSolver::kMumps ? "mumps" : "stage",
                  r.kkt_fallbacks > 0 ? " (fell back to mumps)" : "", r.restoration_phase ? ", restoration phase" : "");
      std::printf("infeasibility %s; worst margins between nodes: cone %.3f m, tilt %.3f deg, speed %.3f m/s, "
                  "thrust %.2f N, altitude %.3f m; %s\n",
                  ToString(r.infeasibility), r.worst_cone_margin_m, r.worst_tilt_margin_rad / fsvf::kDegToRad,
                  r.worst_speed_margin_mps, r.worst_thrust_margin_N, r.worst_altitude_margin_m, r.message.c_str());
      std::printf("%8s %10s %10s %10s %9s %9s %9s %9s %9s %9s %9s\n", "t_s", "r_up", "r_east", "r_north",
                  "v_up", "v_east", "v_north", "T_up", "T_east", "T_north", "m_kg");
      for (const TrajectoryPoint& p : r.trajectory.points) {
        std::printf("%8.3f %10.3f %10.3f %10.3f %9.3f %9.3f %9.3f %9.2f %9.2f %9.2f %9.4f\n", p.t_s, p.r_I_m[0],
                    p.r_I_m[1], p.r_I_m[2], p.v_I_mps[0], p.v_I_mps[1], p.v_I_mps[2], p.thrust_I_N[0],
                    p.thrust_I_N[1], p.thrust_I_N[2], p.mass_kg);
      }
    }
    return IsFlyable(r.status) ? 0 : 1;
  } catch (const fsvf::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "guidance_plan: %s\n", e.what());
    return 2;
  }
}
