// fsw_bench: flies a mission's flight software (MVM + guidance with real Ipopt + control) on the
// fixtures' kinematic stand-in vehicle that follows the reference exactly, FES-style (plans solved
// synchronously, applied at t_apply), and prints JSON: step timing, solve timing, mode sequence and
// the flight-software-only real-time factor. Not a test; a measurement.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "common/cli/config_overrides.hpp"
#include "common/config/config_node.hpp"
#include "common/params/vehicle_loader.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/executive/fsw_adapters.hpp"
#include "flight_sw/test_support/flight_sw_fixture.hpp"

using namespace fsvf;

int main(int argc, char** argv) {
  CLI::App app{"Flight-software step and solve timing on a kinematic vehicle (JSON to stdout)"};
  fsvf::ShowDefaults(app);
  std::string mission_path;
  std::string vehicle_path;
  double duration_s = 120.0;
  double deadline_s = -1.0;
  app.add_option("--mission", mission_path, "mission YAML (its flight_sw: section); default: built-in 3-pad mission");
  app.add_option("--vehicle", vehicle_path, "vehicle YAML; default: built-in DTV numbers");
  app.add_option("--duration", duration_s, "maximum simulated time [s]")->check(fsvf::cli::FiniteRange(1e-3, 3600.0));
  app.add_option("--deadline-s", deadline_s,
                 "override the solver's wall-clock deadline (a deterministic run needs a large one; <= 0: keep)")
      ->check(fsvf::cli::Finite());
  fsvf::OverrideOptions overrides(app);
  fsvf::AddVersionFlag(app, "fsw_bench");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  try {
    VehicleParams vehicle = vehicle_path.empty() ? fsw::test::DtvVehicle() : LoadVehicleFile(vehicle_path);
    fsw::FlightSwParams params = fsw::test::ThreePadParams();
    if (!mission_path.empty()) {
      MissionDocument doc = LoadMissionDocument(mission_path, vehicle_path, overrides.Overrides());
      params = fsw::ParseMissionFlightSw(doc.root, doc.header);
    }
    if (deadline_s > 0.0) params.guidance.solver.deadline_s = deadline_s;
    fsw::FlightSoftware fsw(vehicle, params);
    exec::OptimalPlanSolver solver(params.guidance.solver);

    const TimeNs period = params.period_ns;
    fsw::test::KinematicVehicle kinematic(fsw::test::KinematicParamsOf(vehicle, period));
    const msg::SensorFrame& f = kinematic.Frame();
    nlohmann::json solves = nlohmann::json::array();
    std::vector<double> step_us;
    step_us.reserve(static_cast<std::size_t>(duration_s / NsToSeconds(period)) + 1);
    double solve_total_s = 0;
    const auto wall0 = std::chrono::steady_clock::now();
    std::int64_t k = 0;
    for (; NsToSeconds(k * period) <= duration_s; ++k) {
      while (fsw.WaitingForPlanAt(f.t_ns)) {
        auto req = fsw.TakePlanRequest();
        if (!req) break;
        const std::string reason = req->reason;
        guidance::PlanResult r = solver.Solve(*req);
        solve_total_s += r.result.solve_ms * 1e-3;
        solves.push_back({{"t_request_s", NsToSeconds(req->t_request_ns)},
                          {"reason", reason},
                          {"status", guidance::ToString(r.result.status)},
                          {"kind", guidance::ToString(r.result.kind)},
                          {"iterations", r.result.iterations},
                          {"solve_ms", r.result.solve_ms},
                          {"tf_s", r.result.tf_s},
                          {"fuel_kg", r.result.fuel_kg}});
        fsw.OfferPlanResult(std::move(r));
      }
      const auto s0 = std::chrono::steady_clock::now();
      const msg::ActuatorCommand c = fsw.Step(f);
      step_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - s0).count());
      kinematic.Advance(c, fsw.LastLog());
      if (k > 0 && fsw.Mode() == mvm::Mode::kEngineOff && f.touchdown) break;
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::vector<double> sorted = step_us;
    std::sort(sorted.begin(), sorted.end());
    auto q = [&](double p) { return sorted.empty() ? 0.0 : sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))]; };
    double sum = 0;
    for (double x : step_us) sum += x;
    nlohmann::json modes = nlohmann::json::array();
    for (const fsw::MvmEvent& e : fsw.Events()) {
      if (e.kind == fsw::MvmEventKind::kTransition) modes.push_back(e.to_mode);
    }
    const double sim_s = NsToSeconds(k * period);
    nlohmann::json out = {
        {"steps", step_us.size()},
        {"sim_time_s", sim_s},
        {"wall_time_s", wall_s},
        {"solve_time_s", solve_total_s},
        {"step_us", {{"mean", sum / static_cast<double>(std::max<std::size_t>(1, step_us.size()))},
                     {"p50", q(0.5)}, {"p99", q(0.99)}, {"max", q(1.0)}}},
        {"realtime_factor_fsw_only", sim_s / wall_s},
        {"mode_sequence", modes},
        {"final_r_I_m", {f.r_I_m[0], f.r_I_m[1], f.r_I_m[2]}},
        {"solves", solves}};
    std::cout << out.dump(2) << "\n";
  } catch (const ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
