// Simulator behaviour: faults at their time, ground contact, engine sequence, wind, sensors.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/math/rotation.hpp"
#include "vehicle_sim/environment.hpp"
#include "vehicle_sim/open_loop.hpp"
#include "vehicle_sim/test_support/sim_fixture.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

using namespace fsvf;
using namespace fsvf::vsim;
using namespace fsvf::vsim::test;

namespace {

FaultParams Fault(FaultType type, double t_s) {
  FaultParams f;
  f.type = type;
  f.t_s = t_s;
  return f;
}

}  // namespace

TEST_CASE("thrust range fault clamps the thrust from its time on, mid-step",
          "[vehicle_sim][faults]") {
  SimMissionParams m = Airborne(900.0);
  FaultParams f = Fault(FaultType::kThrustRange, 1.005);
  f.thrust_min_N = 300.0;
  f.thrust_max_N = 700.0;
  m.faults = {f};
  VehicleSimulator sim(TestVehicle(), m);
  RunTo(sim, kNsPerSecond, Cmd(900.0));
  CHECK(sim.Truth().thrust_gross_N == Approx(900.0).margin(1e-9));
  CHECK(sim.Sense().thrust_max_N == 900.0);
  CHECK(sim.Counters().faults_applied == 0);
  RunTo(sim, kNsPerSecond + kDt, Cmd(900.0));
  // Lag from 900 towards 700 starting exactly at 1.005 s ((900-700)/0.35 < 600 N/s: no rate limit).
  CHECK(sim.Truth().thrust_gross_N == Approx(700.0 + 200.0 * std::exp(-0.005 / 0.35)).margin(1e-5));
  const msg::SensorFrame s = sim.Sense();
  CHECK(s.thrust_min_N == 300.0);
  CHECK(s.thrust_max_N == 700.0);
  CHECK(s.vane_max_rad == 30.0 * kDegToRad);  // nothing else changed
  CHECK(sim.Truth().efficiency == 1.0);
  CHECK(sim.Counters().faults_applied == 1);
  // The new minimum holds too: a 100 N command ends at 300 N.
  RunTo(sim, 6 * kNsPerSecond, Cmd(100.0));
  CHECK(sim.Truth().thrust_gross_N == Approx(300.0).margin(1e-3));
}

TEST_CASE("vane range fault cuts the deflection at its time", "[vehicle_sim][faults]") {
  SimMissionParams m = Airborne(600.0);
  FaultParams f = Fault(FaultType::kVaneRange, 1.005);
  f.vane_max_rad = 10.0 * kDegToRad;
  m.faults = {f};
  m.environment.gravity_mps2 = 0.0;
  VehicleSimulator sim(TestVehicle(), m);
  const double dp = 25.0 * kDegToRad;
  RunTo(sim, kNsPerSecond, Cmd(600.0, dp));
  CHECK(sim.Truth().vane_rad[0] == Approx(dp).margin(1e-9));
  RunTo(sim, kNsPerSecond + kDt, Cmd(600.0, dp));
  CHECK(sim.Truth().vane_rad[0] == Approx(10.0 * kDegToRad).margin(1e-12));
  const Vec3 d = sim.Truth().thrust_B_N.normalized();
  CHECK((d - Vec3(std::cos(10 * kDegToRad), 0, -std::sin(10 * kDegToRad))).norm() < 1e-9);
  CHECK(sim.Sense().vane_max_rad == Approx(10.0 * kDegToRad));
  CHECK(sim.Sense().thrust_max_N == 900.0);
  CHECK(sim.Truth().thrust_gross_N == Approx(600.0).margin(1e-6));
}

TEST_CASE("thrust efficiency fault: the command is produced thrust within the reported range",
          "[vehicle_sim][faults]") {
  // One meaning (issue 10 #1): efficiency e = produced / gross thrust; the engine status reports
  // e x [T_min, T_max]; a command T in that range produces T in steady state, burning fuel for T / e.
  SimMissionParams m = Airborne(800.0);
  FaultParams f = Fault(FaultType::kThrustEfficiency, 1.005);
  f.efficiency = 0.8;
  m.faults = {f};
  VehicleParams v = TestVehicle();
  v.aero.ram_drag_s_per_m = 0.0;
  VehicleSimulator sim(v, m);
  RunTo(sim, kNsPerSecond, Cmd(800.0));
  CHECK(sim.Truth().thrust_N == Approx(800.0).margin(1e-6));
  CHECK(sim.Sense().thrust_max_N == 900.0);
  const double v_up_1 = sim.Truth().v_I_mps[0];
  RunTo(sim, kNsPerSecond + kDt, Cmd(800.0));
  // From 1.005 s the gross thrust lags from 800 N towards 800 / 0.8 = 1000 N, clamped to 900 N
  // ((900 - 800) / 0.35 < 600 N/s: no rate limit): T_g = 900 - 100 exp(-(t - 1.005) / 0.35).
  const double tau = 0.35, dt = 0.005;
  const double tg = 900.0 - 100.0 * std::exp(-dt / tau);
  const double tg_integral = 900.0 * dt - 100.0 * tau * (1.0 - std::exp(-dt / tau));
  CHECK(sim.Truth().thrust_gross_N == Approx(tg).margin(1e-6));
  CHECK(sim.Truth().thrust_N == Approx(0.8 * tg).margin(1e-6));
  CHECK(sim.Truth().mass_kg == Approx(61.6 - 4.0e-5 * (800.0 * 1.005 + tg_integral)).epsilon(1e-12));
  const msg::SensorFrame s = sim.Sense();
  CHECK(s.thrust_N == Approx(0.8 * tg).margin(1e-6));
  CHECK(s.thrust_min_N == Approx(0.8 * 130.0));
  CHECK(s.thrust_max_N == Approx(0.8 * 900.0));
  // Acceleration switched exactly at 1.005 s (drag at a few m/s is below 1e-4 m/s over 10 ms).
  const double dv = (800.0 * dt + 0.8 * tg_integral) / 61.6 - kG * 0.01;
  CHECK(sim.Truth().v_I_mps[0] - v_up_1 == Approx(dv).margin(2e-4));
}

TEST_CASE("thrust efficiency 0.85: the reported maximum commanded is the thrust produced",
          "[vehicle_sim][faults][check_case]") {
  // The defect of issue 10 #1: the range was reported scaled, the command clamped to the unscaled
  // range and the efficiency applied again: 765 N commanded gave 650 N and the vehicle crashed.
  SimMissionParams m = Airborne(600.0);
  FaultParams f = Fault(FaultType::kThrustEfficiency, 0.5);
  f.efficiency = 0.85;
  m.faults = {f};
  VehicleParams v = TestVehicle();
  v.aero.ram_drag_s_per_m = 0.0;
  VehicleSimulator sim(v, m);
  RunTo(sim, kNsPerSecond, Cmd(600.0));
  const msg::SensorFrame s = sim.Sense();
  CHECK(s.thrust_min_N == Approx(0.85 * 130.0));
  CHECK(s.thrust_max_N == Approx(765.0));
  RunTo(sim, 8 * kNsPerSecond, Cmd(s.thrust_max_N));
  CHECK(sim.Truth().thrust_N == Approx(765.0).margin(1e-3));
  CHECK(sim.Truth().thrust_gross_N == Approx(900.0).margin(1e-3));
  CHECK(sim.Sense().thrust_N == Approx(765.0).margin(1e-3));  // measured = produced (no noise)
  // Inside the range: 500 N produced from 500 / 0.85 N gross, fuel flow alpha x gross.
  RunTo(sim, 14 * kNsPerSecond, Cmd(500.0));
  CHECK(sim.Truth().thrust_N == Approx(500.0).margin(1e-3));
  const double m0 = sim.Truth().mass_kg;
  RunTo(sim, 15 * kNsPerSecond, Cmd(500.0));
  CHECK(m0 - sim.Truth().mass_kg == Approx(4.0e-5 * 500.0 / 0.85).epsilon(1e-6));
  // Below the reported minimum the engine idles: 0.85 x 130 N produced.
  RunTo(sim, 21 * kNsPerSecond, Cmd(50.0));
  CHECK(sim.Truth().thrust_N == Approx(0.85 * 130.0).margin(1e-3));
}

TEST_CASE("engine_out on a three-engine vehicle: range, spool rate and fuel flow scale by 2/3",
          "[vehicle_sim][faults][check_case]") {
  VehicleParams v = TestVehicle();
  v.engine.engine_count = 3;
  v.engine.thrust_min_N = 390.0;
  v.engine.thrust_max_N = 2700.0;
  v.engine.thrust_rate_max_Nps = 1800.0;
  v.mass = {126.62, 108.0, Vec3(5.7, 18.0, 18.0), 1.2};
  v.aero.ram_drag_s_per_m = 0.0;
  SimMissionParams m = Airborne(1200.0);
  m.faults = {Fault(FaultType::kEngineOut, 1.005)};
  VehicleSimulator sim(v, m);
  RunTo(sim, kNsPerSecond, Cmd(1200.0));
  CHECK(sim.Sense().thrust_max_N == 2700.0);
  CHECK(sim.Truth().engines_running == 3);
  RunTo(sim, kNsPerSecond + kDt, Cmd(1200.0));
  // At 1.005 s one engine's thrust is gone at once (1200 -> 800 N); the two left lag back towards
  // 1200 N ((1200 - 800) / 0.35 = 1143 N/s, below their 1200 N/s rate limit).
  const double tg1 = 1200.0 - 400.0 * std::exp(-0.005 / 0.35);
  CHECK(sim.Truth().thrust_gross_N == Approx(tg1).margin(1e-6));
  CHECK(sim.Truth().engines_running == 2);
  const msg::SensorFrame s = sim.Sense();
  CHECK(s.thrust_min_N == 260.0);   // 390 x 2 / 3, exactly like a thrust_range fault reports it
  CHECK(s.thrust_max_N == 1800.0);  // 2700 x 2 / 3
  CHECK(sim.Counters().faults_applied == 1);
  // Full thrust asked: the spool rate is 2 / 3 of 1800 N/s while the lag asks for more.
  RunTo(sim, kNsPerSecond + 11 * kDt, Cmd(1800.0));
  CHECK(sim.Truth().thrust_gross_N == Approx(tg1 + 1200.0 * 0.1).margin(1e-6));
  // Steady state at the new maximum, and a command above it is clamped there.
  RunTo(sim, 6 * kNsPerSecond, Cmd(2700.0));
  CHECK(sim.Truth().thrust_N == Approx(1800.0).margin(1e-3));
  const double m0 = sim.Truth().mass_kg;
  RunTo(sim, 7 * kNsPerSecond, Cmd(2700.0));
  CHECK(m0 - sim.Truth().mass_kg == Approx(4.0e-5 * 1800.0).epsilon(1e-6));  // 2/3 of full flow
}

TEST_CASE("engine_out on a single-engine vehicle is refused by the simulator",
          "[vehicle_sim][faults]") {
  SimMissionParams m = Airborne(600.0);
  m.faults = {Fault(FaultType::kEngineOut, 1.0)};
  CHECK_THROWS_AS(VehicleSimulator(TestVehicle(), m), std::invalid_argument);
}

TEST_CASE("resting on the pad does not sink or drift until thrust exceeds weight",
          "[vehicle_sim][ground]") {
  SimMissionParams m = Airborne(300.0);
  m.initial.r_I_m = Vec3(0.0, 2.0, -1.0);
  m.environment.wind.steady_I_mps = Vec3(0.0, 5.0, 0.0);
  VehicleSimulator sim(TestVehicle(), m);
  CHECK(sim.Truth().on_ground);
  // 550 N with 10 deg of vane: below the weight (604 N), lateral thrust and wind push sideways.
  RunTo(sim, 3 * kNsPerSecond, Cmd(550.0, 10.0 * kDegToRad));
  CHECK(sim.Truth().r_I_m == Vec3(0.0, 2.0, -1.0));
  CHECK(sim.Truth().v_I_mps == Vec3::Zero());
  CHECK(sim.Truth().q_BI == Quat(1, 0, 0, 0));
  CHECK(sim.Truth().w_B_radps == Vec3::Zero());
  CHECK(sim.Truth().mass_kg < 61.6);
  CHECK(sim.Truth().on_ground);
  CHECK(sim.Sense().on_ground == 1);
  RunTo(sim, 4 * kNsPerSecond, Cmd(800.0));
  CHECK_FALSE(sim.Truth().on_ground);
  CHECK(sim.Truth().r_I_m[0] > 0.05);
  CHECK(sim.Counters().liftoffs == 1);
  CHECK(sim.Counters().root_events == 1);  // liftoff found as a root of (F_up - m g)
  CHECK_FALSE(sim.Touchdown().has_value());
}

TEST_CASE("a lift-off that falls straight back lands again, never below the ground",
          "[vehicle_sim][ground]") {
  // Thrust just above the weight lifts the vehicle off at r_up = 0 exactly; the thrust then decays
  // below the weight and it falls back. The touchdown root starts at g = r_up = 0, where CVODE's
  // root finding does not see the crossing: before the fix the vehicle sank through the ground
  // (found in a closed-loop run: touchdown at 594 N of thrust for 593.5 N of weight, then idle).
  SimMissionParams m = Airborne(61.6 * kG + 0.02);  // 0.02 N above the weight
  m.initial.r_I_m = Vec3::Zero();
  m.integrator.rel_tol = m.integrator.abs_tol = 1e-6;  // the missions' tolerances
  VehicleSimulator sim(TestVehicle(), m);
  REQUIRE(sim.Truth().on_ground);
  double min_up_m = 0.0;
  while (sim.Now() < 3 * kNsPerSecond) {
    REQUIRE(sim.Advance(sim.Now() + kDt, Cmd(300.0)) == StepStatus::kOk);
    min_up_m = std::min(min_up_m, sim.Truth().r_I_m[0]);
  }
  CHECK(sim.Counters().liftoffs >= 1);
  CHECK(min_up_m >= 0.0);
  CHECK(sim.Truth().on_ground);
  CHECK(sim.Truth().r_I_m[0] == 0.0);
  CHECK(sim.Truth().v_I_mps == Vec3::Zero());
  CHECK(sim.Counters().missed_touchdowns == 1);
  // A bounce at lift-off is not the flight's touchdown (it was latched as one, and in 10 m/s wind the
  // flight software then believed it had landed at 4.5 m height: env wnd_04_single).
  CHECK_FALSE(sim.Touchdown().has_value());
  CHECK(sim.Sense().touchdown == 0);
  CHECK(sim.Counters().liftoff_bounces >= 1);
}

TEST_CASE("the touchdown is the first contact after a climb above the arm height",
          "[vehicle_sim][ground]") {
  SimMissionParams m = Airborne(0.0);
  m.initial.r_I_m = Vec3::Zero();
  VehicleSimulator sim(TestVehicle(), m);
  REQUIRE(sim.Truth().on_ground);
  double max_up_m = 0.0;
  while (sim.Now() < 2 * kNsPerSecond) {  // 800 N for 61.6 kg: ~3.2 m/s^2 up
    REQUIRE(sim.Advance(sim.Now() + kDt, Cmd(800.0)) == StepStatus::kOk);
    max_up_m = std::max(max_up_m, sim.Truth().r_I_m[0]);
  }
  REQUIRE(max_up_m > kTouchdownArmHeight_m);
  CHECK_FALSE(sim.Touchdown().has_value());
  while (!sim.Truth().on_ground && sim.Now() < 20 * kNsPerSecond) {
    REQUIRE(sim.Advance(sim.Now() + kDt, Cmd(300.0)) == StepStatus::kOk);
  }
  REQUIRE(sim.Truth().on_ground);
  REQUIRE(sim.Touchdown().has_value());
  CHECK(sim.Touchdown()->vertical_speed_mps < 0.0);
  CHECK(sim.Sense().touchdown == 1);
  CHECK(sim.Counters().liftoff_bounces == 0);
}

TEST_CASE("engine start sequence: starting to idle, then running", "[vehicle_sim][engine]") {
  SimMissionParams m = Airborne(0.0);
  m.initial.engine_running = false;
  m.initial.r_I_m = Vec3::Zero();
  VehicleSimulator sim(TestVehicle(), m);
  CHECK(sim.Sense().engine_state == msg::EngineState::kOff);
  msg::ActuatorCommand start = Cmd(500.0);
  start.engine = msg::EngineRequest::kStart;
  sim.Advance(kDt, start);
  CHECK(sim.Truth().engine_state == msg::EngineState::kStarting);
  RunTo(sim, 5 * kNsPerSecond - kDt, Cmd(500.0));
  CHECK(sim.Truth().engine_state == msg::EngineState::kStarting);
  CHECK(sim.Truth().thrust_gross_N == Approx(130.0).margin(1e-3));  // spooled to idle only
  RunTo(sim, 5 * kNsPerSecond, Cmd(500.0));
  CHECK(sim.Truth().engine_state == msg::EngineState::kRunning);
  RunTo(sim, 9 * kNsPerSecond, Cmd(500.0));
  CHECK(sim.Truth().thrust_gross_N == Approx(500.0).margin(1e-2));
  msg::ActuatorCommand stop = Cmd(500.0);
  stop.engine = msg::EngineRequest::kShutdown;
  sim.Advance(sim.Now() + kDt, stop);
  RunTo(sim, 12 * kNsPerSecond, Cmd(500.0));
  CHECK(sim.Truth().engine_state == msg::EngineState::kOff);
  CHECK(sim.Truth().thrust_gross_N == 0.0);
}

TEST_CASE("discrete gusts: 14 m/s towards the West from 2 s for 2 s", "[vehicle_sim][wind]") {
  WindParams w;
  GustParams g;
  g.start_s = 2.0;
  g.duration_s = 2.0;
  g.speed_mps = 14.0;
  g.towards_I = Vec3(0, -1, 0);
  w.gusts = {g};
  CHECK(GustVelocity(w, 1.99) == Vec3::Zero());
  CHECK(GustVelocity(w, 2.0) == Vec3(0, -14, 0));
  CHECK(GustVelocity(w, 3.99) == Vec3(0, -14, 0));
  CHECK(GustVelocity(w, 4.0) == Vec3::Zero());
  w.gusts[0].shape = GustShape::kOneMinusCos;
  w.gusts[0].ramp_s = 0.5;
  CHECK(GustVelocity(w, 2.25)[1] == Approx(-7.0));
  CHECK(GustVelocity(w, 3.0)[1] == Approx(-14.0));
  CHECK(GustVelocity(w, 3.75)[1] == Approx(-7.0));

  SimMissionParams m = Airborne(600.0);
  w.gusts[0].shape = GustShape::kStep;
  m.environment.wind = w;
  VehicleSimulator sim(TestVehicle(), m);
  RunTo(sim, 2 * kNsPerSecond, Cmd(600.0));
  CHECK(sim.Truth().wind_I_mps == Vec3::Zero());  // wind of the step [1.99, 2.00)
  sim.Advance(sim.Now() + kDt, Cmd(600.0));
  CHECK(sim.Truth().wind_I_mps == Vec3(0, -14, 0));
  RunTo(sim, 3 * kNsPerSecond, Cmd(600.0));
  CHECK(sim.Truth().v_I_mps[1] < -0.1);  // drag pushes the vehicle West
}

TEST_CASE("Dryden turbulence has the MIL-F-8785C low-altitude sigma and correlation",
          "[vehicle_sim][wind]") {
  WindParams w;
  w.turbulence.enabled = true;
  w.turbulence.wind_speed_20ft_mps = 10.0;
  w.turbulence.airspeed_min_mps = 5.0;
  WindModel model(w, 123);
  // 50 m/s of airspeed keeps the correlation times short (~1.3 s) so 1e4 s give tight statistics.
  const double h_m = 10.0, h_ft = h_m / 0.3048, airspeed = 50.0;
  const double sigma_w = 1.0;
  const double sigma_u = sigma_w / std::pow(0.177 + 0.000823 * h_ft, 0.4);
  const double l_u_m = h_ft / std::pow(0.177 + 0.000823 * h_ft, 1.2) * 0.3048;
  const int n = 1000000;
  double s_u = 0, s_uu = 0, s_ww = 0, s_u1 = 0, prev_u = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 t = model.Step(k * kDt, kDt, h_m, Vec3(0.0, 0.0, airspeed));
    const double u = t[2], wz = t[0];  // calm: u along North, w Up
    s_u += u;
    s_uu += u * u;
    s_ww += wz * wz;
    if (k > 0) s_u1 += u * prev_u;
    prev_u = u;
  }
  CHECK(std::sqrt(s_uu / n) == Approx(sigma_u).epsilon(0.05));
  CHECK(std::sqrt(s_ww / n) == Approx(sigma_w).epsilon(0.05));
  CHECK(s_u1 / s_uu == Approx(std::exp(-airspeed * 0.01 / l_u_m)).epsilon(2e-3));
  CHECK(std::fabs(s_u / n) < 0.1 * sigma_u);
}

TEST_CASE("sensor noise has the configured mean and standard deviation",
          "[vehicle_sim][sensors]") {
  SimMissionParams m = Airborne(300.0);
  m.initial.r_I_m = Vec3::Zero();
  m.sensors.position_noise_m = 0.1;
  m.sensors.position_bias_m = Vec3(0.05, -0.02, 0.01);
  m.sensors.velocity_noise_mps = 0.2;
  m.sensors.attitude_noise_rad = 0.5 * kDegToRad;
  m.sensors.mass_noise_kg = 0.1;
  m.sensors.mass_bias_kg = 0.3;
  m.dispersions.sensor_noise_scale = 2.0;  // doubles every sigma, not the biases
  VehicleSimulator sim(TestVehicle(), m);
  const int n = 20000;
  Vec3 sr = Vec3::Zero(), srr = Vec3::Zero(), sa = Vec3::Zero(), saa = Vec3::Zero();
  double sv = 0, svv = 0, sm = 0, smm = 0;
  for (int k = 0; k < n; ++k) {
    const msg::SensorFrame f = sim.Sense();
    const Vec3 r(f.r_I_m[0], f.r_I_m[1], f.r_I_m[2]);
    sr += r;
    srr += r.cwiseProduct(r);
    const Vec3 dtheta = 2.0 * Vec3(f.q_BI[1], f.q_BI[2], f.q_BI[3]);  // truth is the identity
    sa += dtheta;
    saa += dtheta.cwiseProduct(dtheta);
    sv += f.v_I_mps[1];
    svv += f.v_I_mps[1] * f.v_I_mps[1];
    sm += f.mass_kg;
    smm += f.mass_kg * f.mass_kg;
  }
  const Vec3 mean_r = sr / n;
  const Vec3 std_r = (srr / n - mean_r.cwiseProduct(mean_r)).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    CHECK(mean_r[i] == Approx(m.sensors.position_bias_m[i]).margin(4 * 0.2 / std::sqrt(n)));
    CHECK(std_r[i] == Approx(0.2).epsilon(0.03));
    CHECK(std::sqrt(saa[i] / n) == Approx(1.0 * kDegToRad).epsilon(0.03));
    CHECK(std::fabs(sa[i] / n) < 4 * kDegToRad / std::sqrt(n));
  }
  CHECK(std::fabs(sv / n) < 4 * 0.4 / std::sqrt(n));  // no velocity bias configured
  CHECK(std::sqrt(svv / n) == Approx(0.4).epsilon(0.03));
  CHECK(sm / n == Approx(61.6 + 0.3).margin(4 * 0.2 / std::sqrt(n)));
  CHECK(std::sqrt(smm / n - (sm / n) * (sm / n)) == Approx(0.2).epsilon(0.03));
}

TEST_CASE("same seed and commands give bit-identical frames; another seed does not",
          "[vehicle_sim][sensors][determinism]") {
  auto run = [](std::uint64_t seed) {
    SimMissionParams m = Airborne(620.0);
    m.initial.r_I_m = Vec3(10, 0, 0);
    m.header.seed = seed;
    m.sensors.position_noise_m = 0.05;
    m.sensors.rate_noise_radps = 0.01;
    m.environment.wind.turbulence.enabled = true;
    m.environment.wind.turbulence.wind_speed_20ft_mps = 8.0;
    m.integrator.rel_tol = m.integrator.abs_tol = 1e-6;
    VehicleSimulator sim(TestVehicle(), m);
    std::vector<msg::SensorFrame> frames;
    for (int k = 0; k < 300; ++k) {
      frames.push_back(sim.Sense());
      const double t = 0.01 * k;
      sim.Advance(sim.Now() + kDt, Cmd(620.0 + 30.0 * std::sin(t), 0.01 * std::sin(2 * t)));
    }
    frames.push_back(sim.Sense());
    return frames;
  };
  const auto a = run(5), b = run(5), c = run(6);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(msg::SensorFrame)) == 0);
  CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof(msg::SensorFrame)) != 0);
  CHECK(a.back().step == 300);
}

TEST_CASE("the sensor seed alone changes the noise, not the truth (turbulence off)",
          "[vehicle_sim][sensors][determinism]") {
  // The turbulence stream has its own seed: with turbulence off only the sensor stream can make two
  // seeds differ, so this fails if the sensor generator ignores the mission seed.
  auto run = [](std::uint64_t seed, std::vector<StateVector>& truth) {
    SimMissionParams m = Airborne(620.0);
    m.initial.r_I_m = Vec3(10, 0, 0);
    m.header.seed = seed;
    m.sensors.position_noise_m = 0.05;
    m.sensors.rate_noise_radps = 0.01;
    m.sensors.thrust_noise_N = 2.0;
    m.integrator.rel_tol = m.integrator.abs_tol = 1e-6;
    VehicleSimulator sim(TestVehicle(), m);
    std::vector<msg::SensorFrame> frames;
    for (int k = 0; k < 100; ++k) {
      frames.push_back(sim.Sense());
      sim.Advance(sim.Now() + kDt, Cmd(620.0 + 30.0 * std::sin(0.01 * k)));  // not from the frames
      truth.push_back(sim.State());
    }
    return frames;
  };
  std::vector<StateVector> ta, tb, tc;
  const auto a = run(5, ta), b = run(5, tb), c = run(6, tc);
  REQUIRE(ta.size() == tc.size());
  CHECK(std::memcmp(ta.data(), tc.data(), ta.size() * sizeof(StateVector)) == 0);  // same truth
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(msg::SensorFrame)) == 0);
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    differing += (a[k].r_I_m[0] != c[k].r_I_m[0] && a[k].w_B_radps[2] != c[k].w_B_radps[2] &&
                  a[k].thrust_N != c[k].thrust_N) ? 1 : 0;
  }
  CHECK(differing == 100);
}

TEST_CASE("bad commands and times are counted, never thrown", "[vehicle_sim][robustness]") {
  VehicleSimulator sim(TestVehicle(), Airborne(600.0));
  msg::ActuatorCommand bad = Cmd(std::nan(""));
  CHECK(sim.Advance(kDt, bad) == StepStatus::kInvalidCommand);
  CHECK(sim.Advance(kDt, Cmd(600.0)) == StepStatus::kInvalidTime);
  CHECK(sim.Counters().invalid_commands == 1);
  CHECK(sim.Counters().invalid_times == 1);
  CHECK(std::isfinite(sim.Truth().r_I_m[0]));
}

TEST_CASE("open-loop profile interpolates and sequences the engine", "[vehicle_sim][open_loop]") {
  OpenLoopParams p;
  p.present = true;
  p.engine_start_s = 1.0;
  p.shutdown_s = 9.0;
  p.profile = {{0.0, 100.0, 0, 0, 0}, {2.0, 300.0, 0.2, 0, 0}, {4.0, 300.0, 0, 0, 0}};
  CHECK(OpenLoopCommand(p, 0, msg::EngineState::kOff).engine == msg::EngineRequest::kNone);
  CHECK(OpenLoopCommand(p, kNsPerSecond, msg::EngineState::kOff).engine == msg::EngineRequest::kStart);
  CHECK(OpenLoopCommand(p, kNsPerSecond, msg::EngineState::kStarting).engine == msg::EngineRequest::kNone);
  const auto c = OpenLoopCommand(p, kNsPerSecond, msg::EngineState::kRunning);
  CHECK(c.thrust_cmd_N == Approx(200.0));
  CHECK(c.vane_pitch_rad == Approx(0.1));
  CHECK(OpenLoopCommand(p, 5 * kNsPerSecond, msg::EngineState::kRunning).thrust_cmd_N == 300.0);
  CHECK(OpenLoopCommand(p, 9 * kNsPerSecond, msg::EngineState::kRunning).engine ==
        msg::EngineRequest::kShutdown);
}

TEST_CASE("fuel used counts from the mission's initial mass, not the wet mass", "[vehicle_sim][engine]") {
  SimMissionParams m = Airborne(800.0);
  m.initial.mass_kg = 55.0;  // part-filled tanks
  VehicleSimulator sim(TestVehicle(), m);
  RunTo(sim, kNsPerSecond, Cmd(800.0));
  // m_dot = -alpha T at constant 800 N: 1 s burns alpha * 800 kg (eq. 1).
  CHECK(sim.Truth().mass_kg == Approx(55.0 - 4.0e-5 * 800.0).epsilon(1e-10));
  CHECK(sim.Truth().fuel_used_kg == Approx(4.0e-5 * 800.0).epsilon(1e-8));
}
