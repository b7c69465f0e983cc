#include "facility/fes/fes_runner.hpp"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include <fmt/format.h>

#include "common/msg/digest.hpp"
#include "flight_sw/core/flight_software.hpp"
#include "flight_sw/core/fsw_run_outputs.hpp"
#include "flight_sw/guidance/planner/warm_start_solver.hpp"
#include "vehicle_sim/run_end.hpp"
#include "vehicle_sim/sim_log.hpp"
#include "vehicle_sim/sim_run_outputs.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::facility {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

FesResult RunFes(const MissionFile& m, const FesOptions& opt) {
  namespace fs = std::filesystem;
  FesResult res;
  run::RunRecord& rec = res.record;
  rec = NewRecord(m, run::RunKind::kFes, "fes");
  vsim::VehicleSimulator sim(m.sim.vehicle, m.sim.mission);
  fsw::FlightSoftware fsw(m.sim.vehicle, m.fsw);
  guidance::SolverOptions solver_options = m.fsw.guidance.solver;
  // The deadline is wall-clock: in the FES it must sit far above any solve time, so that the flight
  // never depends on machine load (max_iterations still bounds a solve).
  if (opt.solver_deadline_s > 0.0) solver_options.deadline_s = opt.solver_deadline_s;
  guidance::WarmStartSolver solver(solver_options);

  const fs::path out(opt.out_dir);
  std::unique_ptr<vsim::SimLog> sim_log;
  std::unique_ptr<fsw::FlightLogFile> flight_log;
  if (!opt.out_dir.empty()) {
    fs::create_directories(out);
    sim_log = std::make_unique<vsim::SimLog>((out / "log.csv").string());
    flight_log = std::make_unique<fsw::FlightLogFile>(out / "flight_log.csv");
  }

  const TimeNs dt_ns = m.fsw.period_ns;
  vsim::RunEndDetector run_end(SecondsToNs(m.sim.mission.header.duration_s),
                               SecondsToNs(opt.stop_after_shutdown_s));
  vsim::SimFactsTracker sim_facts(sim.Truth());
  msg::StreamDigest digest;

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
      guidance::PlanResult result = solver.Solve(*req);
      solver_d += Clock::now() - s0;
      res.solves.push_back(fsw::MakePlanRecord(*req, result));
      fsw.OfferPlanResult(std::move(result));
    }
    if (sim_log) {
      sim_log->Write(sim.Truth(), cmd, step);
      flight_log->Write(fsw.LastLog());
    }
    const auto a0 = Clock::now();
    sim.Advance(sim.Now() + dt_ns, cmd);
    sim_d += Clock::now() - a0;
    ++step;
    sim_facts.Update(sim.Truth());
    if (run_end.Update(sim.Now(), sim.Truth().engine_state, cmd.mode)) break;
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

  // The record: both halves, filled by the same code the two SVF processes use, then the verdict.
  vsim::AddSimOutputs(sim, sim_facts, rec);
  if (sim_log) {
    sim_log->Flush();
    flight_log->Close();
  }
  fsw::WriteFlightSwOutputs(out, m.sim.mission.header.name, fsw, res.solves, rec);
  Judge(m.criteria, m.sim.mission.header.pads, rec);
  rec.command_digest = digest.Hex();
  rec.commands = digest.Count();
  rec.wall_time_s = res.wall_time_s;
  rec.realtime_factor = res.realtime_factor;
  rec.details["steps"] = step;
  rec.details["cpu_time_s"] = res.cpu_time_s;
  rec.details["realtime_factor_cpu"] = res.realtime_factor_cpu;
  rec.details["time_split_s"] = {
      {"simulator", res.sim_wall_s}, {"flight_software", res.fsw_wall_s}, {"solver", res.solver_wall_s},
      {"other", res.wall_time_s - res.sim_wall_s - res.fsw_wall_s - res.solver_wall_s}};
  rec.details["solver_deadline_s"] = solver_options.deadline_s;
  if (!opt.campaign_row.is_null()) rec.details["campaign"] = opt.campaign_row;

  if (!opt.out_dir.empty()) {
    vsim::WriteResolvedConfig(out, m.sim);
    run::WriteSummary(out, rec);  // before plotting: the plots' titles read the verdict
    if (opt.plot && !PlotRunFolder(opt.out_dir)) {
      rec.details["plot_error"] = "see plot.err";
      run::WriteSummary(out, rec);
    }
  }
  return res;
}

bool PlotRunFolder(const std::string& run_dir) {
  bool ok = true;
  for (const char* script : {"plot_trajectory.py", "plot_timeseries.py"}) {
    if (!std::filesystem::exists(std::string(FSVF_SOURCE_DIR) + "/scripts/" + script)) continue;
    const std::string cmdline =
        fmt::format("/usr/bin/python3 '{}/scripts/{}' '{}' > /dev/null 2>> '{}/plot.err'",
                    FSVF_SOURCE_DIR, script, run_dir, run_dir);
    ok = std::system(cmdline.c_str()) == 0 && ok;
  }
  // plot.err only when a plot had something to say (an empty file in every run folder says nothing).
  std::error_code ec;
  const std::filesystem::path err = std::filesystem::path(run_dir) / "plot.err";
  if (std::filesystem::exists(err, ec) && std::filesystem::file_size(err, ec) == 0) std::filesystem::remove(err, ec);
  return ok;
}

}  // namespace fsvf::facility
