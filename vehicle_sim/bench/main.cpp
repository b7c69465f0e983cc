// vehicle_sim_bench: 60 s hover with Dryden turbulence, 100 Hz command updates from a simple
// attitude/position-hold law written here, one core. Prints (and writes) JSON with the realtime factor.
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "common/math/rotation.hpp"
#include "common/params/vehicle_loader.hpp"
#include "vehicle_sim/sim_run_outputs.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace {

using fsvf::Mat3;

// CPU time of this thread: on a shared machine the wall clock also counts time spent waiting to run.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
using fsvf::Vec3;

// PD position hold -> desired thrust direction -> PD attitude -> vane deflections (eq. 8 inverted).
fsvf::msg::ActuatorCommand HoldLaw(const fsvf::msg::SensorFrame& f, const fsvf::VehicleParams& v,
                                   double g, const Vec3& r_ref) {
  const Vec3 r(f.r_I_m[0], f.r_I_m[1], f.r_I_m[2]);
  const Vec3 vel(f.v_I_mps[0], f.v_I_mps[1], f.v_I_mps[2]);
  const fsvf::Quat q(f.q_BI[0], f.q_BI[1], f.q_BI[2], f.q_BI[3]);
  const Mat3 R = fsvf::DcmBodyToInertial(q);
  Vec3 a_cmd = 1.0 * (r_ref - r) - 1.8 * vel;
  a_cmd[1] = std::clamp(a_cmd[1], -3.0, 3.0);
  a_cmd[2] = std::clamp(a_cmd[2], -3.0, 3.0);
  const Vec3 f_des = f.mass_kg * (a_cmd + Vec3(g, 0.0, 0.0));
  const Vec3 x_B_I = R.col(0);
  const double thrust = std::clamp(f_des.dot(x_B_I), f.thrust_min_N, f.thrust_max_N);
  const Vec3 e_B = R.transpose() * x_B_I.cross(f_des.normalized());  // tilt error (small angle)
  const Vec3 w(f.w_B_radps[0], f.w_B_radps[1], f.w_B_radps[2]);
  const Vec3& J = v.mass.inertia_diag_kgm2;
  const Vec3 m_des = J.cwiseProduct(16.0 * e_B - 8.0 * w);
  const double t_eff = std::max(f.thrust_N, 50.0);
  const double lim = f.vane_max_rad;
  fsvf::msg::ActuatorCommand c;
  c.t_ns = f.t_ns;
  c.step = f.step;
  c.mode = 2;
  c.thrust_cmd_N = thrust;
  c.vane_pitch_rad = std::clamp(-m_des[1] / (v.engine.lever_thrust_m * t_eff), -lim, lim);
  c.vane_yaw_rad = std::clamp(-m_des[2] / (v.engine.lever_thrust_m * t_eff), -lim, lim);
  c.vane_roll_rad = std::clamp(m_des[0] / (v.vanes.roll_gain_m * t_eff), -lim, lim);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vehicle_sim_bench: realtime factor of the vehicle simulator (60 s, turbulence)"};
  fsvf::ShowDefaults(app);
  std::string out = "out/bench/vehicle_sim.json";
  std::string vehicle_path = std::string(FSVF_SOURCE_DIR) + "/config/vehicles/dtv_single.yaml";
  std::string method = "adams";
  double duration_s = 60.0, rtol = 1e-6, atol = 1e-6;
  int repeats = 3, max_nonlin_iters = 3, max_order = 0;
  double nonlin_conv_coef = 0.1;
  bool no_init_step = false;
  app.add_option("--out", out, "JSON output file")->check(fsvf::cli::WritableFile());
  app.add_option("--vehicle", vehicle_path, "vehicle file");
  app.add_option("--duration", duration_s, "simulated seconds")->check(fsvf::cli::Positive());
  app.add_option("--method", method, "adams or bdf")->check(CLI::IsMember({"adams", "bdf"}));
  app.add_option("--rtol", rtol, "relative tolerance")->check(fsvf::cli::Positive());
  app.add_option("--atol", atol, "absolute tolerance")->check(fsvf::cli::Positive());
  app.add_option("--repeats", repeats, "runs; the fastest wall time is reported")->check(fsvf::cli::IntRange(1, 1000));
  app.add_option("--max-nonlin-iters", max_nonlin_iters, "CVODE corrector iterations")->check(fsvf::cli::IntRange(1, 100));
  app.add_option("--nonlin-conv-coef", nonlin_conv_coef, "CVODE nonlinear convergence coefficient")
      ->check(fsvf::cli::Positive());
  app.add_option("--max-order", max_order, "CVODE maximum order (0: default; adams <= 12, bdf <= 5)")
      ->check(fsvf::cli::IntRange(0, 12));
  app.add_flag("--no-init-step", no_init_step, "let CVODE estimate the first step after each reinit");
  fsvf::AddVersionFlag(app, "vehicle_sim_bench");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  try {
    const fsvf::VehicleParams vehicle = fsvf::LoadVehicleFile(vehicle_path);
    fsvf::SimMissionParams m;
    m.header.name = "bench_hover_turbulence";
    m.header.duration_s = duration_s;
    m.header.seed = 42;
    m.header.gnc_rate_hz = 100.0;
    m.integrator.method = method;
    m.integrator.rel_tol = rtol;
    m.integrator.abs_tol = atol;
    m.integrator.max_nonlin_iters = max_nonlin_iters;
    m.integrator.nonlin_conv_coef = nonlin_conv_coef;
    m.integrator.max_order = max_order;
    m.integrator.init_step_from_last = !no_init_step;
    m.header.pads.push_back({"takeoff", Vec3::Zero()});
    m.touchdown_pad = "takeoff";
    m.initial.r_I_m = Vec3(10.0, 0.0, 0.0);
    m.initial.engine_running = true;
    m.initial.thrust_N = vehicle.mass.mass_wet_kg * m.environment.gravity_mps2;
    m.environment.wind.steady_I_mps = Vec3(0.0, 3.0, 0.0);
    m.environment.wind.turbulence.enabled = true;
    m.environment.wind.turbulence.wind_speed_20ft_mps = 7.7;  // 15 kt: "light" at low altitude

    const fsvf::TimeNs period = fsvf::PeriodNs(m.header.gnc_rate_hz);
    const auto n_steps = static_cast<std::int64_t>(std::llround(duration_s * m.header.gnc_rate_hz));
    struct Result {
      double wall_s = 1e300, cpu_s = 1e300, max_dev_m = 0.0;
      fsvf::vsim::SimCounters counters;
      fsvf::vsim::TruthState truth;
    };
    auto run = [&](const fsvf::SimMissionParams& mm, int reps) {
      Result res;
      for (int rep = 0; rep < reps; ++rep) {
        fsvf::vsim::VehicleSimulator sim(vehicle, mm);
        const Vec3 r_ref = mm.initial.r_I_m;
        res.max_dev_m = 0.0;
        const auto w0 = std::chrono::steady_clock::now();
        const double c0 = ThreadCpuSeconds();
        for (std::int64_t k = 0; k < n_steps; ++k) {
          const fsvf::msg::SensorFrame f = sim.Sense();
          const auto cmd = HoldLaw(f, vehicle, mm.environment.gravity_mps2, r_ref);
          sim.Advance((k + 1) * period, cmd);
          res.max_dev_m = std::max(res.max_dev_m, (sim.Truth().r_I_m - r_ref).norm());
        }
        const double cpu_s = ThreadCpuSeconds() - c0;
        const double wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        res.wall_s = std::min(res.wall_s, wall_s);
        res.cpu_s = std::min(res.cpu_s, cpu_s);
        res.counters = sim.Counters();
        res.truth = sim.Truth();
      }
      return res;
    };
    auto per_step = [&](std::int64_t count) {
      return static_cast<double>(count) / static_cast<double>(n_steps);
    };
    // Accuracy reference: the same flight at rel/abs tol 1e-9.
    fsvf::SimMissionParams m_ref = m;
    m_ref.integrator.rel_tol = m_ref.integrator.abs_tol = 1e-9;
    const Result ref = run(m_ref, 1);
    auto describe = [&](const std::string& name, const fsvf::SimMissionParams& mm, const Result& r) {
      nlohmann::json v;
      v["name"] = name;
      v["integrator"] = {{"method", mm.integrator.method},
                         {"rel_tol", mm.integrator.rel_tol},
                         {"abs_tol", mm.integrator.abs_tol},
                         {"max_order", mm.integrator.max_order},
                         {"max_nonlin_iters", mm.integrator.max_nonlin_iters},
                         {"nonlin_conv_coef", mm.integrator.nonlin_conv_coef},
                         {"init_step_from_last", mm.integrator.init_step_from_last}};
      v["wall_s"] = r.wall_s;
      v["cpu_s"] = r.cpu_s;
      v["realtime_factor"] = duration_s / r.wall_s;
      v["realtime_factor_cpu"] = duration_s / r.cpu_s;
      v["us_per_step_cpu"] = 1e6 * r.cpu_s / static_cast<double>(n_steps);
      v["rhs_evals_per_step"] = per_step(r.counters.rhs_evals);
      v["cvode_steps_per_step"] = per_step(r.counters.cvode_steps);
      v["error_test_failures"] = r.counters.error_test_failures;
      v["final_position_error_vs_tol_1e-9_m"] = (r.truth.r_I_m - ref.truth.r_I_m).norm();
      return v;
    };
    const Result main_res = run(m, repeats);
    // Variant for the report: looser tolerance and order limit (same reinit policy).
    fsvf::SimMissionParams m_fast = m;
    m_fast.integrator.rel_tol = m_fast.integrator.abs_tol = 1e-5;
    m_fast.integrator.max_order = 3;
    const Result fast_res = run(m_fast, repeats);

    nlohmann::json j = describe(m.header.name, m, main_res);
    j["benchmark"] = m.header.name;
    j["vehicle"] = vehicle.name;
    j["simulated_s"] = duration_s;
    j["gnc_rate_hz"] = m.header.gnc_rate_hz;
    j["steps"] = n_steps;
    j["counters"] = fsvf::vsim::ToJson(main_res.counters);
    j["airborne_at_end"] = !main_res.truth.on_ground;
    j["max_position_deviation_m"] = main_res.max_dev_m;
    j["final_tilt_deg"] = main_res.truth.tilt_rad * fsvf::kRadToDeg;
    j["final_r_I_m"] = {main_res.truth.r_I_m[0], main_res.truth.r_I_m[1], main_res.truth.r_I_m[2]};
    j["variants"] = nlohmann::json::array({describe("tol_1e-5_order_3", m_fast, fast_res)});
    j["git_revision"] = FSVF_GIT_REVISION;
    const std::filesystem::path p(out);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    std::ofstream(out) << j.dump(2) << "\n";
    std::cout << j.dump(2) << "\n";
    return 0;
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
