// guidance_bench: a seeded set of DTV guidance problems (ascent, descent, retarget mid-descent, engine
// fault, fuel-limited), each solved cold and then warm (replanning dt later from the predicted state,
// warm-started from the shifted plan), written as JSON in the layout of the reference's Table 1.
#include <sys/utsname.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace {

using fsvf::Vec3;
using fsvf::kDegToRad;
using namespace fsvf::guidance;

constexpr double kG = 9.80665;

OptimalProblem DtvBase() {
  OptimalProblem p;
  p.gravity_I_mps2 = Vec3(-kG, 0.0, 0.0);
  p.alpha_s_per_m = 4.0e-5;
  p.mass_kg = 61.6;
  p.mass_dry_kg = 52.0;
  p.thrust_min_N = 130.0;
  p.thrust_max_N = 900.0;
  p.thrust_rate_max_Nps = 600.0;
  p.tilt_max_rad = 30.0 * kDegToRad;
  p.beta_per_m = 1.0e-4;
  p.nu_D = 0.05;
  p.glide_slope_rad = 30.0 * kDegToRad;
  p.v_max_mps = 15.0;
  p.lambda1 = 1e-3;
  p.lambda2 = 10.0;
  p.r_tol_m = 0.1;
  p.v_tol_mps = 0.05;
  p.tf_min_s = 5.0;
  p.tf_max_s = 120.0;
  return p;
}

struct Case {
  std::string category;
  OptimalProblem problem;
};

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}
  double U(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  Vec3 Horizontal(double radius) {
    const double a = U(0.0, 2.0 * fsvf::kPi);
    return Vec3(0.0, radius * std::cos(a), radius * std::sin(a));
  }
  // A pad at horizontal distance <= d_max from r, with r inside its glide cone (with a margin).
  Vec3 PadInCone(const Vec3& r, double d_max, double tan_gs) {
    const double d_cone = 0.85 * r[0] / tan_gs;
    const double d = U(0.0, std::min(d_max, d_cone));
    Vec3 pad = Vec3(0.0, r[1], r[2]) + Horizontal(d);
    pad[0] = 0.0;
    return pad;
  }

  Case Ascent(bool fault) {
    OptimalProblem p = DtvBase();
    p.mass_kg = 61.6 - U(0.0, 0.3);
    p.r0_I_m = Vec3(4.5 + U(-0.1, 0.1), U(-0.3, 0.3), U(-0.3, 0.3));
    p.v0_I_mps = Vec3(3.0 + U(-0.2, 0.2), U(-0.1, 0.1), U(-0.1, 0.1));
    p.thrust0_I_N = Vec3(p.mass_kg * kG * U(0.98, 1.03), U(-5.0, 5.0), U(-5.0, 5.0));
    const double alt = U(20.0, 150.0);
    p.rf_I_m = Vec3(alt, 0.0, 0.0) + Horizontal(U(0.0, std::min(120.0, 1.4 * alt)));
    p.vf_I_mps = Vec3::Zero();
    p.glide_apex_I_m = Vec3::Zero();  // takeoff pad
    if (fault) Degrade(p);
    return {fault ? "engine_fault" : "ascent", p};
  }
  Case Descent(bool fault, bool fuel_short) {
    OptimalProblem p = DtvBase();
    p.mass_kg = fuel_short ? p.mass_dry_kg + U(0.1, 0.45) : U(56.0, 60.5);
    const double alt = U(20.0, 150.0);
    p.r0_I_m = Vec3(alt, 0.0, 0.0) + Horizontal(U(0.0, 100.0));
    p.v0_I_mps = Vec3(U(-0.2, 0.2), U(-0.2, 0.2), U(-0.2, 0.2));
    p.thrust0_I_N = Vec3(p.mass_kg * kG, 0.0, 0.0);
    const Vec3 pad = PadInCone(p.r0_I_m, 150.0, std::tan(p.glide_slope_rad));
    p.rf_I_m = pad + Vec3(4.0, 0.0, 0.0);
    p.vf_I_mps = Vec3(-0.5, 0.0, 0.0);
    p.glide_apex_I_m = pad;
    if (fault) Degrade(p);
    return {fuel_short ? "fuel_limited" : (fault ? "engine_fault" : "descent"), p};
  }
  Case Retarget() {
    OptimalProblem p = DtvBase();
    p.mass_kg = U(55.0, 59.0);
    const double alt = U(30.0, 110.0);
    p.r0_I_m = Vec3(alt, 0.0, 0.0) + Horizontal(U(0.0, 80.0));
    p.v0_I_mps = Vec3(U(-8.0, -2.0), U(-4.0, 4.0), U(-4.0, 4.0));
    const Vec3 tilt = Horizontal(U(0.0, 0.15 * p.mass_kg * kG));
    p.thrust0_I_N = Vec3(p.mass_kg * kG * U(0.8, 1.1), tilt[1], tilt[2]);
    const Vec3 pad = PadInCone(p.r0_I_m, 150.0, std::tan(p.glide_slope_rad));
    p.rf_I_m = pad + Vec3(4.0, 0.0, 0.0);
    p.vf_I_mps = Vec3(-0.5, 0.0, 0.0);
    p.glide_apex_I_m = pad;
    return {"retarget", p};
  }
  // Engine fault spec: thrust range [300, 700] N, tilt 10 deg; current thrust clipped into range.
  static void Degrade(OptimalProblem& p) {
    p.thrust_min_N = 300.0;
    p.thrust_max_N = 700.0;
    p.tilt_max_rad = 10.0 * kDegToRad;
    const double n = p.thrust0_I_N.norm();
    p.thrust0_I_N *= std::clamp(n, 300.0, 700.0 * 0.95) / n;
  }

 private:
  std::mt19937_64 rng_;
};

struct Timing {
  double ms;
  int iterations;
  bool ok;
  double cpu_ms;
};

// Thread CPU time: meaningful even when other jobs share the cores (wall time is what flight needs).
double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

nlohmann::json Stats(const std::vector<Timing>& s) {
  nlohmann::json j;
  j["count"] = s.size();
  if (s.empty()) return j;
  std::vector<double> ms, cpu;
  std::vector<int> it;
  int ok = 0;
  for (const Timing& x : s) {
    cpu.push_back(x.cpu_ms);
    ms.push_back(x.ms);
    it.push_back(x.iterations);
    ok += x.ok ? 1 : 0;
  }
  std::sort(ms.begin(), ms.end());
  std::sort(it.begin(), it.end());
  auto q = [&](double f) {
    const double pos = f * static_cast<double>(ms.size() - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    const double w = pos - static_cast<double>(i);
    return i + 1 < ms.size() ? ms[i] * (1.0 - w) + ms[i + 1] * w : ms[i];
  };
  double sum = 0.0;
  for (double v : ms) sum += v;
  j["median_ms"] = q(0.5);
  j["mean_ms"] = sum / static_cast<double>(ms.size());
  j["max_ms"] = ms.back();
  j["min_ms"] = ms.front();
  j["p99_ms"] = q(0.99);
  j["iterations_median"] = it[it.size() / 2];
  j["iterations_max"] = it.back();
  j["success_rate"] = static_cast<double>(ok) / static_cast<double>(s.size());
  std::sort(cpu.begin(), cpu.end());
  j["cpu_median_ms"] = cpu[cpu.size() / 2];
  j["cpu_max_ms"] = cpu.back();
  return j;
}

std::string CpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      return c == std::string::npos ? line : line.substr(c + 2);
    }
  }
  return "unknown";
}


}  // namespace

/// The bench's settings (its command line).
struct BenchArgs {
  int count = 240;
  std::uint64_t seed = 20261214;
  int nodes = 30;
  double replan_dt_s = 0.5;
  bool verbose = false;
  bool no_baseline = false;
  std::string kkt = "stage";
};

/// The three solvers: the one benchmarked, a long reference that decides feasibility, and Ipopt's
/// MUMPS on the same cold problems (the baseline, timed apart; also checks the two agree).
struct BenchSolvers {
  OptimalGuidance& guidance;
  OptimalGuidance& reference;
  OptimalGuidance& baseline;
};

/// What the problems gave, accumulated.
struct BenchTally {
  std::vector<Timing> cold, warm, base_cold;
  std::map<std::string, std::pair<std::vector<Timing>, std::vector<Timing>>> by_cat;
  std::map<std::string, int> kinds;
  int feasible = 0, infeasible_confirmed = 0, fallbacks = 0, restorations = 0;
  double max_fuel_rel_diff = 0.0;
  nlohmann::json failures = nlohmann::json::array();
};

/// One problem: solved cold, then warm-started replan_dt later; timed and tallied.
void RunCase(int i, const Case& c, const BenchArgs& args, const BenchSolvers& solvers, Generator& gen,
             BenchTally& t) {
  const double replan_dt_s = args.replan_dt_s;
  const double c0 = CpuMs();
  const SolveResult rc = solvers.guidance.Solve(c.problem);
  const double cpu_cold = CpuMs() - c0;
  double cpu_warm = 0.0;
  // Replan dt later from the state predicted by the plan (plus small tracking errors), warm-started.
  OptimalProblem pw = c.problem;
  SolveResult rw;
  bool have_warm = false;
  if (IsFlyable(rc.status)) {
    const TrajectoryPoint s = Sample(rc.trajectory, replan_dt_s);
    pw.r0_I_m = s.r_I_m + Vec3(gen.U(-0.05, 0.05), gen.U(-0.05, 0.05), gen.U(-0.05, 0.05));
    pw.v0_I_mps = s.v_I_mps + Vec3(gen.U(-0.05, 0.05), gen.U(-0.05, 0.05), gen.U(-0.05, 0.05));
    pw.thrust0_I_N = s.thrust_I_N;
    pw.mass_kg = s.mass_kg;
    pw.tf_min_s = std::max(0.5, c.problem.tf_min_s - replan_dt_s);
    pw.tf_max_s = c.problem.tf_max_s - replan_dt_s;
    const Trajectory w = Shifted(rc.trajectory, replan_dt_s, args.nodes);
    const double c1 = CpuMs();
    rw = solvers.guidance.Solve(pw, &w);
    cpu_warm = CpuMs() - c1;
    have_warm = true;
  }
  bool feasible_case = IsFlyable(rc.status) && (!have_warm || IsFlyable(rw.status));
  if (!feasible_case) {
    // Is it feasible at all? A long cold solve decides (not timed in the statistics).
    const SolveResult rr = solvers.reference.Solve(have_warm ? pw : c.problem);
    if (IsFlyable(rr.status)) {
      feasible_case = true;
    } else {
      ++t.infeasible_confirmed;
    }
    t.failures.push_back({{"index", i}, {"category", c.category}, {"cold", ToString(rc.status)},
                        {"warm", have_warm ? ToString(rw.status) : "not_run"},
                        {"reference", ToString(rr.status)}, {"cold_ms", rc.solve_ms}});
  }
  if (!feasible_case) return;
  ++t.feasible;
  t.fallbacks += rc.kkt_fallbacks + (have_warm ? rw.kkt_fallbacks : 0);
  t.restorations += (rc.restoration_phase ? 1 : 0) + (have_warm && rw.restoration_phase ? 1 : 0);
  if (!args.no_baseline) {
    const double b0 = CpuMs();
    const SolveResult rb = solvers.baseline.Solve(c.problem);
    t.base_cold.push_back(Timing{rb.solve_ms, rb.iterations, IsFlyable(rb.status), CpuMs() - b0});
    if (IsFlyable(rb.status) && IsFlyable(rc.status) && rb.kind == rc.kind && rb.fuel_kg > 0.0) {
      t.max_fuel_rel_diff = std::max(t.max_fuel_rel_diff, std::abs(rc.fuel_kg - rb.fuel_kg) / rb.fuel_kg);
    }
  }
  t.kinds[ToString(rc.kind)]++;
  const Timing sc{rc.solve_ms, rc.iterations, IsFlyable(rc.status), cpu_cold};
  t.cold.push_back(sc);
  t.by_cat[c.category].first.push_back(sc);
  // A failed cold solve leaves no plan to warm-start from: it counts as a warm failure too.
  const Timing sw = have_warm ? Timing{rw.solve_ms, rw.iterations, IsFlyable(rw.status), cpu_warm} : Timing{rc.solve_ms, 0, false, cpu_cold};
  t.warm.push_back(sw);
  t.by_cat[c.category].second.push_back(sw);
  if (args.verbose) {
    std::fprintf(stderr, "%4d %-13s cold %-10s %-17s %6.2f ms %3d it tf %6.2f fuel %.4f | warm %-10s %6.2f ms %3d it\n",
                 i, c.category.c_str(), ToString(rc.status), ToString(rc.kind), rc.solve_ms, rc.iterations,
                 rc.tf_s, rc.fuel_kg, have_warm ? ToString(rw.status) : "-", sw.ms, sw.iterations);
  }
}

/// The bench's JSON (docs/performance.md).
nlohmann::json BenchJson(const BenchArgs& args, const BenchTally& t) {
  nlohmann::json j;
  j["cold"] = Stats(t.cold);
  j["warm"] = Stats(t.warm);
  j["count"] = args.count;
  j["feasible_count"] = t.feasible;
  j["infeasible_confirmed"] = t.infeasible_confirmed;
  j["seed"] = args.seed;
  j["nodes"] = args.nodes;
  j["replan_dt_s"] = args.replan_dt_s;
  j["kinds_solved"] = t.kinds;
  j["failures"] = t.failures;
  j["kkt_solver"] = args.kkt;
  j["kkt_fallbacks_to_mumps"] = t.fallbacks;
  j["restoration_phases"] = t.restorations;
  if (!args.no_baseline) {
    j["baseline_mumps_cold"] = Stats(t.base_cold);
    const double bm = j["baseline_mumps_cold"].value("median_ms", 0.0);
    const double cm = j["cold"].value("median_ms", 0.0);
    j["speedup_cold_median_vs_mumps"] = cm > 0.0 ? bm / cm : 0.0;
    j["max_fuel_rel_diff_vs_mumps"] = t.max_fuel_rel_diff;
  }
  for (auto& [cat, cw] : t.by_cat) {
    j["categories"][cat] = {{"cold", Stats(cw.first)}, {"warm", Stats(cw.second)}};
  }
  utsname u{};
  uname(&u);
  j["machine"] = {{"cpu", CpuModel()},
                  {"kernel", std::string(u.sysname) + " " + u.release},
                  {"hardware_concurrency", std::thread::hardware_concurrency()},
                  {"ipopt", "3.11.9 (Debian)"},
                  {"version", FSVF_VERSION},
                  {"git_revision", FSVF_GIT_REVISION}};
  return j;
}

/// The summary lines on stdout.
void PrintBench(const nlohmann::json& j, const BenchArgs& args, const BenchTally& t, const std::string& out) {
  std::printf("kkt %s: fallbacks to MUMPS %d, restoration phases %d",
              args.kkt.c_str(), t.fallbacks, t.restorations);
  if (!args.no_baseline) {
    std::printf("; MUMPS baseline cold median %.2f ms (x%.2f), max fuel difference %.2e",
                j["baseline_mumps_cold"].value("median_ms", 0.0), j.value("speedup_cold_median_vs_mumps", 0.0),
                t.max_fuel_rel_diff);
  }
  std::printf("\n");
  std::printf("cold: median %.2f ms, mean %.2f, p99 %.2f, max %.2f, iterations median %d, success %.3f, cpu median %.2f ms\n",
              j["cold"].value("median_ms", 0.0), j["cold"].value("mean_ms", 0.0), j["cold"].value("p99_ms", 0.0),
              j["cold"].value("max_ms", 0.0), j["cold"].value("iterations_median", 0),
              j["cold"].value("success_rate", 0.0), j["cold"].value("cpu_median_ms", 0.0));
  std::printf("warm: median %.2f ms, mean %.2f, p99 %.2f, max %.2f, iterations median %d, success %.3f, cpu median %.2f ms\n",
              j["warm"].value("median_ms", 0.0), j["warm"].value("mean_ms", 0.0), j["warm"].value("p99_ms", 0.0),
              j["warm"].value("max_ms", 0.0), j["warm"].value("iterations_median", 0),
              j["warm"].value("success_rate", 0.0), j["warm"].value("cpu_median_ms", 0.0));
  std::printf("count %d, feasible %d, written to %s\n", args.count, t.feasible, out.c_str());
}

int main(int argc, char** argv) {
  CLI::App cli{"Benchmark the optimal guidance (cold and warm-started solves) on a seeded DTV problem set"};
  fsvf::ShowDefaults(cli);
  std::string out = "out/bench/guidance.json";
  BenchArgs args;
  double deadline_s = 2.0;
  double warm_mu = 1e-8;
  bool no_warm_mult = false, warm_adaptive = false;
  cli.add_option("--out", out, "output JSON file")->check(fsvf::cli::WritableFile());
  cli.add_option("--count", args.count, "number of problems (>= 1)")->check(CLI::Range(1, 100000));
  cli.add_option("--seed", args.seed, "RNG seed");
  cli.add_option("--nodes", args.nodes, "grid nodes")->check(CLI::Range(kMinNodes, kMaxNodes));
  cli.add_option("--replan-dt", args.replan_dt_s, "warm replanning offset [s]")->check(fsvf::cli::FiniteRange(0.0, 5.0));
  std::vector<std::string> ipopt_opts;
  cli.add_option("--ipopt", ipopt_opts, "expert Ipopt option override name=value (repeatable)");
  cli.add_option("--deadline", deadline_s, "per-solve deadline [s] (raise it under valgrind)")->check(fsvf::cli::Positive());
  cli.add_option("--warm-mu", warm_mu, "mu_init of warm starts")->check(fsvf::cli::Positive());
  cli.add_flag("--no-warm-multipliers", no_warm_mult, "warm-start the primal point only");
  cli.add_flag("--warm-adaptive", warm_adaptive, "adaptive (not monotone) mu strategy for warm starts");
  cli.add_option("--kkt", args.kkt, "linear solver of the KKT system")->check(CLI::IsMember({"stage", "mumps"}));
  cli.add_flag("--no-baseline", args.no_baseline, "skip the MUMPS baseline (cold solves of the same set)");
  cli.add_flag("--verbose", args.verbose, "one line per problem on stderr");
  fsvf::AddVersionFlag(cli, "guidance_bench");
  if (const auto code = fsvf::ParseCommandLine(cli, argc, argv)) return *code;

  SolverOptions so;
  so.nodes = args.nodes;
  so.kkt_solver = args.kkt == "mumps" ? KktSolver::kMumps : KktSolver::kStage;
  so.deadline_s = deadline_s;
  so.warm_start_mu_init = warm_mu;
  so.warm_start_multipliers = !no_warm_mult;
  so.warm_start_monotone_mu = !warm_adaptive;
  for (const std::string& kv : ipopt_opts) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "guidance_bench: --ipopt expects name=value, got %s\n", kv.c_str());
      return 2;
    }
    so.ipopt_options.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  OptimalGuidance guidance(so);
  SolverOptions ref_opt = so;
  ref_opt.deadline_s = 10.0;
  ref_opt.max_iterations = 3000;
  OptimalGuidance reference(ref_opt);
  // Baseline: Ipopt's MUMPS on the same cold problems (timed apart; also checks the two agree).
  SolverOptions base_opt = so;
  base_opt.kkt_solver = KktSolver::kMumps;
  OptimalGuidance baseline(base_opt);

  Generator gen(args.seed);
  BenchTally t;
  // Warm up (first MUMPS/Ipopt call allocates).
  const OptimalProblem warm_up = gen.Descent(false, false).problem;
  (void)guidance.Solve(warm_up);
  if (!args.no_baseline) (void)baseline.Solve(warm_up);
  for (int i = 0; i < args.count; ++i) {
    Case c;
    switch (i % 6) {
      case 0: c = gen.Ascent(false); break;
      case 1: c = gen.Descent(false, false); break;
      case 2: c = gen.Retarget(); break;
      case 3: c = (i % 12 == 3) ? gen.Ascent(true) : gen.Descent(true, false); break;
      case 4: c = gen.Descent(false, true); break;
      default: c = gen.Descent(false, false); break;
    }
    RunCase(i, c, args, {guidance, reference, baseline}, gen, t);
  }
  const nlohmann::json j = BenchJson(args, t);
  const std::filesystem::path path(out);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream f(out);
  if (!f) {
    std::fprintf(stderr, "guidance_bench: cannot write %s\n", out.c_str());
    return 2;
  }
  f << j.dump(1) << "\n";
  PrintBench(j, args, t, out);
  return 0;
}
