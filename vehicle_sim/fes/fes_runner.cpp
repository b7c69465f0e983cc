#include "vehicle_sim/fes/fes_runner.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "common/msg/digest.hpp"
#include "flight_sw/core/flight_software.hpp"
#include "flight_sw/executive/fsw_adapters.hpp"
#include "vehicle_sim/run_end.hpp"
#include "vehicle_sim/run_folder.hpp"
#include "vehicle_sim/sim_log.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::fes {
namespace {

int ClosestPad(const std::vector<fsw::Pad>& pads, const Vec3& r_I_m) {
  int best = -1;
  double best_d = 0;
  for (std::size_t i = 0; i < pads.size(); ++i) {
    const double d = (pads[i].r_I_m - r_I_m).tail<2>().norm();
    if (best < 0 || d < best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace

FesMission LoadFesMission(const std::string& mission_path, const std::string& vehicle_override) {
  FesMission m;
  m.path = mission_path;
  m.sim = LoadSimMission(mission_path, vehicle_override);
  m.fsw = fsw::ParseMissionFlightSw(m.sim.mission_root);
  if (m.sim.mission_root.Has("pass_criteria")) {
    ConfigNode c = m.sim.mission_root.Child("pass_criteria");
    m.criteria = ParsePassCriteria(c);
  } else {
    m.sim.mission_root.Fail("pass_criteria", "missing required key (every mission states its expected outcome)");
  }
  if (fsw::FindPad(m.fsw.targets.pads, m.criteria.landing_pad) < 0) {
    ConfigNode c = m.sim.mission_root.Child("pass_criteria");
    c.Fail("landing_pad", "no pad named '" + m.criteria.landing_pad + "' in pads");
  }
  return m;
}

FesResult RunFes(const FesMission& m, const FesOptions& opt) {
  namespace fs = std::filesystem;
  FesResult res;
  vsim::VehicleSimulator sim(m.sim.vehicle, m.sim.mission);
  fsw::FlightSoftware fsw(m.sim.vehicle, m.fsw);
  guidance::SolverOptions solver_options = m.fsw.guidance.solver;
  // The deadline is wall-clock: in the FES it must sit far above any solve time, so that the flight
  // never depends on machine load (max_iterations still bounds a solve).
  if (opt.solver_deadline_s > 0.0) solver_options.deadline_s = opt.solver_deadline_s;
  exec::OptimalPlanSolver solver(solver_options);

  std::unique_ptr<vsim::SimLog> sim_log;
  std::ofstream flight_log;
  std::string row;
  if (!opt.out_dir.empty()) {
    fs::create_directories(opt.out_dir);
    sim_log = std::make_unique<vsim::SimLog>((fs::path(opt.out_dir) / "log.csv").string());
    flight_log.open(fs::path(opt.out_dir) / "flight_log.csv");
    if (!flight_log) throw std::runtime_error(opt.out_dir + "/flight_log.csv: cannot open for writing");
    flight_log << fsw::CsvHeader() << '\n';
  }

  const TimeNs dt_ns = m.fsw.period_ns;
  const TimeNs t_end_ns = SecondsToNs(m.sim.mission.duration_s);
  const TimeNs stop_after_ns = SecondsToNs(opt.stop_after_shutdown_s);
  msg::StreamDigest digest;
  FlightFacts& f = res.facts;
  vsim::RunEndDetector run_end(t_end_ns, stop_after_ns);
  int last_mode = static_cast<int>(fsw.Mode());
  res.mode_sequence.push_back(last_mode);

  const auto wall0 = Clock::now();
  const double cpu0 = ThreadCpuSeconds();
  Clock::duration sim_d{}, fsw_d{}, solver_d{};
  std::uint32_t step = 0;
  for (;;) {
    const auto c0 = Clock::now();
    msg::SensorFrame frame = sim.Sense();
    frame.step = step;
    const auto c1 = Clock::now();
    const msg::ActuatorCommand cmd = fsw.Step(frame);
    const auto c2 = Clock::now();
    sim_d += c1 - c0;
    fsw_d += c2 - c1;
    digest.Add(cmd);
    // Synchronous solver: the plan is ready before the next period, applied at its t_apply.
    if (auto req = fsw.TakePlanRequest()) {
      const auto s0 = Clock::now();
      fsw::PlanResult result = solver.Solve(*req);
      solver_d += Clock::now() - s0;
      fsw::PlanRecord s = fsw::MakePlanRecord(*req, result);
      res.solves.push_back(std::move(s));
      fsw.OfferPlanResult(std::move(result));
    }
    if (sim_log) {
      sim_log->Write(sim.Truth(), cmd);
      row.clear();
      fsw::AppendCsvRow(fsw.LastLog(), row);
      flight_log << row;
    }
    const int mode = static_cast<int>(fsw.Mode());
    if (mode != last_mode) {
      res.mode_sequence.push_back(mode);
      last_mode = mode;
    }
    const auto a0 = Clock::now();
    sim.Advance(sim.Now() + dt_ns, cmd);
    sim_d += Clock::now() - a0;
    ++step;

    const vsim::TruthState& truth = sim.Truth();
    f.max_altitude_m = std::max(f.max_altitude_m, truth.r_I_m[0]);
    f.ever_airborne |= !truth.on_ground;
    if (run_end.Update(sim.Now(), truth.engine_state, cmd.mode)) break;
  }
  res.wall_time_s = Seconds(Clock::now() - wall0);
  res.cpu_time_s = ThreadCpuSeconds() - cpu0;
  res.sim_time_s = NsToSeconds(sim.Now());
  res.realtime_factor = res.wall_time_s > 0 ? res.sim_time_s / res.wall_time_s : 0.0;
  res.realtime_factor_cpu = res.cpu_time_s > 0 ? res.sim_time_s / res.cpu_time_s : 0.0;
  // Wall-clock split (steady_clock is cheap enough to read around every call); the rest is logging.
  res.sim_wall_s = Seconds(sim_d);
  res.fsw_wall_s = Seconds(fsw_d);
  res.solver_wall_s = Seconds(solver_d);
  res.command_digest = digest.Hex();

  // Facts from the simulator's touchdown record and the flight software's events.
  const auto& pads = m.fsw.targets.pads;
  if (const auto& td = sim.Touchdown()) {
    f.touched_down = true;
    const int closest = ClosestPad(pads, td->r_I_m);
    f.touchdown_pad = closest >= 0 ? pads[static_cast<std::size_t>(closest)].name : "";
    const int crit = fsw::FindPad(pads, m.criteria.landing_pad);
    f.landing_error_m = (td->r_I_m - pads[static_cast<std::size_t>(crit)].r_I_m).tail<2>().norm();
    f.touchdown_vz_mps = -td->vertical_speed_mps;
    f.tilt_deg = td->tilt_rad * kRadToDeg;
    f.rate_norm_dps = td->rate_norm_radps * kRadToDeg;
  }
  for (const auto& e : fsw.Events()) {
    if (e.kind == fsw::MvmEventKind::kPlanApplied) {
      ++f.plans_applied;
      f.plan_reasons.emplace_back(e.detail);
      f.min_error_used |=
          std::strcmp(e.what, guidance::ToString(guidance::ProblemKind::kMinLandingError)) == 0;
    }
    f.emergency |= e.kind == fsw::MvmEventKind::kEmergency;
  }
  f.final_mode = static_cast<int>(fsw.Mode());
  res.verdict = Evaluate(m.criteria, f);
  fsw::MarkApplied(fsw.Events(), res.solves);

  // summary.json
  const nlohmann::json solves = fsw::PlanRecordsJson(res.solves);
  const auto& c = fsw.Counters();
  nlohmann::json& j = res.summary;
  j["mission"] = m.sim.mission.name;
  j["expected_outcome"] = m.sim.mission.expected_outcome;
  j["pass"] = res.verdict.pass;
  j["failures"] = res.verdict.failures;
  j["criteria"] = ToJson(m.criteria);
  j["touched_down"] = f.touched_down;
  j["touchdown_pad"] = f.touchdown_pad;
  j["landing_error_m"] = f.landing_error_m;
  j["touchdown_vz_mps"] = f.touchdown_vz_mps;
  j["tilt_deg"] = f.tilt_deg;
  j["rate_norm_dps"] = f.rate_norm_dps;
  // From the mission's initial mass (the simulator's own fuel_used_kg counts from the vehicle's
  // wet mass: /tmp/bugs_for_vehicle_sim.md).
  const double m0_kg = m.sim.mission.initial.mass_kg > 0.0 ? m.sim.mission.initial.mass_kg
                                                          : m.sim.vehicle.mass.mass_wet_kg;
  j["fuel_used_kg"] = m0_kg - (sim.Touchdown() ? sim.Touchdown()->mass_kg : sim.Truth().mass_kg);
  j["max_altitude_m"] = f.max_altitude_m;
  j["mode_sequence"] = res.mode_sequence;
  j["emergency"] = f.emergency;
  j["min_error_used"] = f.min_error_used;
  j["plans_applied"] = f.plans_applied;
  j["solves"] = solves;
  j["sim_time_s"] = res.sim_time_s;
  j["wall_time_s"] = res.wall_time_s;
  j["realtime_factor"] = res.realtime_factor;
  j["cpu_time_s"] = res.cpu_time_s;
  j["realtime_factor_cpu"] = res.realtime_factor_cpu;
  j["time_split_s"] = {{"simulator", res.sim_wall_s}, {"flight_software", res.fsw_wall_s},
                       {"solver", res.solver_wall_s},
                       {"other", res.wall_time_s - res.sim_wall_s - res.fsw_wall_s - res.solver_wall_s}};
  j["solver_deadline_s"] = solver_options.deadline_s;
  j["command_digest"] = res.command_digest;
  j["steps"] = step;
  if (sim.Touchdown()) j["touchdown"] = vsim::ToJson(*sim.Touchdown());
  j["sim_counters"] = vsim::ToJson(sim.Counters());
  j["fsw_counters"] = {{"steps", c.steps}, {"plans_requested", c.plans_requested},
                       {"plans_applied", c.plans_applied}, {"plans_failed", c.plans_failed},
                       {"plans_discarded", c.plans_discarded},
                       {"requests_overwritten", c.requests_overwritten},
                       {"events_dropped", c.events_dropped},
                       {"non_monotonic_frames", c.non_monotonic_frames}};
  j["git_revision"] = FSVF_GIT_REVISION;
  j["seed"] = m.sim.mission.seed;

  if (!opt.out_dir.empty()) {
    const fs::path out(opt.out_dir);
    sim_log->Flush();
    flight_log.flush();
    std::string events = fsw::EventsCsvHeader() + "\n";
    for (const auto& e : fsw.Events()) fsw::AppendEventCsv(e, events);
    WriteText(out / "events.csv", events);
    WriteText(out / "summary.json", j.dump(2) + "\n");
    WriteText(out / "plans.json", fsw::PlansJson(m.sim.mission.name, m.fsw, res.solves).dump(1) + "\n");
    vsim::WriteResolvedConfig((out / "config.resolved.yaml").string(), m.sim, m.path);
    if (opt.plot) {
      const std::string cmdline = fmt::format(
          "/usr/bin/python3 '{}/scripts/plot_trajectory.py' '{}' > /dev/null 2> '{}/plot.err'",
          FSVF_SOURCE_DIR, out.string(), out.string());
      if (std::system(cmdline.c_str()) != 0) res.summary["plot_error"] = "see plot.err";
    }
  }
  return res;
}

}  // namespace fsvf::fes
