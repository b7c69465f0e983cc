// Check cases of the vehicle simulator against independent references: closed-form solutions,
// conservation laws, an RK4 integrator written here, ISA table values and MIL-spec statistics.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "common/math/rotation.hpp"
#include "vehicle_sim/environment.hpp"
#include "vehicle_sim/vehicle_model.hpp"
#include "vehicle_sim/test_support/sim_fixture.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

using namespace fsvf;
using namespace fsvf::vsim;
using namespace fsvf::vsim::test;

namespace {

VehicleParams NoAero(VehicleParams v) {
  v.aero.cd_area_axial_m2 = v.aero.cd_area_lateral_m2 = v.aero.ram_drag_s_per_m = 0.0;
  return v;
}

SimMissionParams TestMission() {
  SimMissionParams m;
  m.header.pads = {{"takeoff", Vec3::Zero()}, {"landing", Vec3(0.0, 3.0, 4.0)}};
  m.touchdown_pad = "landing";
  m.integrator.rel_tol = 1e-10;
  m.integrator.abs_tol = 1e-10;
  return m;
}

}  // namespace

TEST_CASE("free fall follows the analytic parabola", "[vehicle_sim][check_case]") {
  SimMissionParams m = TestMission();
  m.initial.r_I_m = Vec3(200.0, 1.0, 2.0);
  VehicleSimulator sim(NoAero(TestVehicle()), m);
  for (int s = 1; s <= 4; ++s) {
    RunTo(sim, s * kNsPerSecond, Cmd(0));
    const double t = s;
    CHECK(sim.Truth().r_I_m[0] == Approx(200.0 - 0.5 * kG * t * t).margin(1e-7));
    CHECK(sim.Truth().v_I_mps[0] == Approx(-kG * t).margin(1e-8));
    CHECK(sim.Truth().r_I_m[1] == 1.0);
    CHECK(sim.Truth().r_I_m[2] == 2.0);
    CHECK(sim.Truth().mass_kg == 61.6);
  }
  CHECK_FALSE(sim.Touchdown().has_value());
}

TEST_CASE("touchdown is found at the root with the right state, then the vehicle rests",
          "[vehicle_sim][check_case][ground]") {
  SimMissionParams m = TestMission();
  const double h0 = 5.0;
  m.initial.r_I_m = Vec3(h0, 0.5, 4.0);
  m.initial.q_BI = QuatFromAxisAngle(Vec3(0, 1, 0), 3.0 * kDegToRad);
  VehicleSimulator sim(NoAero(TestVehicle()), m);
  RunTo(sim, 2 * kNsPerSecond, Cmd(0));
  REQUIRE(sim.Touchdown().has_value());
  const TouchdownRecord& td = *sim.Touchdown();
  CHECK(td.t_s == Approx(std::sqrt(2.0 * h0 / kG)).margin(1e-7));
  CHECK(td.vertical_speed_mps == Approx(-std::sqrt(2.0 * kG * h0)).margin(1e-6));
  CHECK(td.tilt_rad == Approx(3.0 * kDegToRad).margin(1e-12));
  CHECK(td.rate_norm_radps == Approx(0.0).margin(1e-12));
  CHECK(td.fuel_used_kg == Approx(0.0).margin(1e-12));
  CHECK(td.pad_name == "landing");
  CHECK(td.position_error_m == Approx(std::hypot(0.5 - 3.0, 4.0 - 4.0)).margin(1e-9));
  CHECK(sim.Truth().on_ground);
  CHECK(sim.Truth().r_I_m[0] == 0.0);
  CHECK(sim.Truth().v_I_mps.norm() == 0.0);
  CHECK(sim.Counters().touchdowns == 1);
  RunTo(sim, 3 * kNsPerSecond, Cmd(0));
  CHECK(sim.Truth().r_I_m == Vec3(0.0, 0.5, 4.0));
  CHECK(sim.Sense().touchdown == 1);
}

TEST_CASE("constant-thrust vertical flight matches the rocket equation with gravity",
          "[vehicle_sim][check_case]") {
  VehicleParams v = NoAero(TestVehicle());
  v.engine.alpha_s_per_m = 1.0e-3;  // strong depletion so the log term matters
  v.engine.thrust_max_N = 2000.0;
  v.vanes.deflection_max_rad = 30.0 * kDegToRad;
  SimMissionParams m = TestMission();
  const double thrust = 800.0, m0 = v.mass.mass_wet_kg, h0 = 10.0;
  m.initial.r_I_m = Vec3(h0, 0, 0);
  m.initial.engine_running = true;
  m.initial.thrust_N = thrust;
  VehicleSimulator sim(v, m);
  const double a = v.engine.alpha_s_per_m;
  for (int s = 1; s <= 5; ++s) {
    RunTo(sim, s * kNsPerSecond, Cmd(thrust));
    const double t = s;
    const double u = 1.0 - a * thrust * t / m0;  // m(t) / m0
    const double v_ref = -std::log(u) / a - kG * t;
    const double r_ref = h0 + (u * std::log(u) - u + 1.0) * m0 / (a * a * thrust) - 0.5 * kG * t * t;
    CHECK(sim.Truth().mass_kg == Approx(m0 * u).epsilon(1e-12));
    CHECK(sim.Truth().v_I_mps[0] == Approx(v_ref).epsilon(1e-8));
    CHECK(sim.Truth().r_I_m[0] == Approx(r_ref).epsilon(1e-8));
  }
}

TEST_CASE("torque-free rigid body conserves energy and angular momentum",
          "[vehicle_sim][check_case]") {
  VehicleParams v = NoAero(TestVehicle());
  v.mass.inertia_diag_kgm2 = Vec3(1.2, 8.0, 6.0);
  SimMissionParams m = TestMission();
  m.environment.gravity_mps2 = 0.0;
  m.initial.r_I_m = Vec3(100, 0, 0);
  m.initial.w_B_radps = Vec3(2.0, 0.3, -0.5);
  VehicleSimulator sim(v, m);
  const Vec3 J = v.mass.inertia_diag_kgm2;
  auto energy = [&](const TruthState& t) { return 0.5 * t.w_B_radps.dot(J.cwiseProduct(t.w_B_radps)); };
  auto momentum = [&](const TruthState& t) -> Vec3 {
    return DcmBodyToInertial(t.q_BI.normalized()) * J.cwiseProduct(t.w_B_radps);
  };
  const double e0 = energy(sim.Truth());
  const Vec3 h0 = momentum(sim.Truth());
  RunTo(sim, 10 * kNsPerSecond, Cmd(0));
  CHECK(std::fabs(energy(sim.Truth()) / e0 - 1.0) < 1e-7);
  CHECK((momentum(sim.Truth()) - h0).norm() / h0.norm() < 1e-7);
  CHECK(std::fabs(sim.Truth().q_BI.norm() - 1.0) < 1e-8);
  CHECK(sim.Truth().w_B_radps[1] != Approx(0.3));  // it did tumble (the test is not vacuous)
}

TEST_CASE("hover trim is an equilibrium", "[vehicle_sim][check_case]") {
  VehicleParams v = TestVehicle();
  SimMissionParams m = TestMission();
  m.initial.r_I_m = Vec3(10, 0, 0);
  m.initial.engine_running = true;
  SECTION("without fuel burn the state does not move") {
    v.engine.alpha_s_per_m = 0.0;
    const double trim = v.mass.mass_wet_kg * kG;
    m.initial.thrust_N = trim;
    VehicleSimulator sim(v, m);
    RunTo(sim, 10 * kNsPerSecond, Cmd(trim));
    CHECK((sim.Truth().r_I_m - Vec3(10, 0, 0)).norm() < 1e-9);
    CHECK(sim.Truth().v_I_mps.norm() < 1e-9);
    CHECK(sim.Truth().w_B_radps.norm() == 0.0);
  }
  SECTION("with fuel burn, trimming to the current weight climbs only by the engine lag") {
    m.initial.thrust_N = v.mass.mass_wet_kg * kG;
    VehicleSimulator sim(v, m);
    for (int k = 0; k < 1000; ++k) {
      sim.Advance(sim.Now() + kDt, Cmd(sim.Truth().mass_kg * kG));
    }
    // The command falls at alpha T g N/s; the lagged thrust exceeds it by tau alpha m g^2, an
    // excess acceleration a = tau alpha g^2 after the first tau: dh ~ a (t - tau)^2 / 2.
    const double tau = v.engine.time_constant_s;
    const double a = tau * v.engine.alpha_s_per_m * kG * kG;
    CHECK(sim.Truth().r_I_m[0] - 10.0 == Approx(0.5 * a * (10.0 - tau) * (10.0 - tau)).epsilon(0.05));
    CHECK(sim.Truth().mass_kg < v.mass.mass_wet_kg - 0.2);
  }
}

TEST_CASE("ISA troposphere matches the standard table", "[vehicle_sim][check_case][atmosphere]") {
  CHECK(IsaTroposphere(0.0).density_kgpm3 == Approx(1.2250).epsilon(1e-4));
  CHECK(IsaTroposphere(1000.0).density_kgpm3 == Approx(1.1117).epsilon(1e-4));
  CHECK(IsaTroposphere(5000.0).density_kgpm3 == Approx(0.73612).epsilon(1e-4));
  CHECK(IsaTroposphere(11000.0).density_kgpm3 == Approx(0.36392).epsilon(1e-4));
  CHECK(IsaTroposphere(11000.0).temperature_K == Approx(216.65).epsilon(1e-6));
  CHECK(IsaTroposphere(0.0, 15.0).density_kgpm3 == Approx(101325.0 / (287.05287 * 303.15)));
}

TEST_CASE("falling with drag reaches the terminal velocity", "[vehicle_sim][check_case][aero]") {
  VehicleParams v = NoAero(TestVehicle());
  v.aero.cd_area_axial_m2 = 2.0;  // v_t ~ 22 m/s, time constant ~2.3 s
  SimMissionParams m = TestMission();
  m.integrator.rel_tol = m.integrator.abs_tol = 1e-8;
  m.initial.r_I_m = Vec3(2000, 0, 0);
  VehicleSimulator sim(v, m);
  RunTo(sim, 30 * kNsPerSecond, Cmd(0));
  const double h = sim.Truth().r_I_m[0];
  // Independent ISA density: rho0 (1 - L h / T0)^(g0 / (R L) - 1).
  const double rho = 1.225 * std::pow(1.0 - 0.0065 * h / 288.15, 9.80665 / (287.05287 * 0.0065) - 1.0);
  const double v_t = std::sqrt(2.0 * v.mass.mass_wet_kg * kG / (rho * 2.0));
  CHECK(-sim.Truth().v_I_mps[0] == Approx(v_t).epsilon(5e-3));
  CHECK(h < 2000.0 - 500.0);
}

TEST_CASE("CVODE agrees with a fine fixed-step RK4 on a manoeuvre", "[vehicle_sim][check_case]") {
  VehicleParams v = TestVehicle();
  v.engine.beta_per_m = 1.0e-4;
  SimMissionParams m = TestMission();
  m.initial.r_I_m = Vec3(20, 0, 0);
  m.initial.engine_running = true;
  m.initial.thrust_N = 620.0;
  m.environment.wind.steady_I_mps = Vec3(0.0, 3.0, -2.0);
  VehicleSimulator sim(v, m);
  StateVector x = sim.State();
  const ModelParams& p = sim.Model();
  constexpr int kSub = 100;  // RK4 at 0.1 ms
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    const msg::ActuatorCommand c = Cmd(650.0 + 100.0 * std::sin(t), 2.0 * kDegToRad * std::sin(3 * t),
                                       1.5 * kDegToRad * std::cos(2 * t), 1.0 * kDegToRad);
    sim.Advance(sim.Now() + kDt, c);
    ModelInput in;
    in.thrust_target = ThrustTarget::kCommand;
    in.thrust_cmd_gross_N = c.thrust_cmd_N;
    in.thrust_rate_max_Nps = v.engine.thrust_rate_max_Nps;
    in.thrust_min_N = v.engine.thrust_min_N;
    in.thrust_max_N = v.engine.thrust_max_N;
    in.vane_cmd_rad[0] = c.vane_pitch_rad;
    in.vane_cmd_rad[1] = c.vane_yaw_rad;
    in.vane_cmd_rad[2] = c.vane_roll_rad;
    in.vane_max_rad = v.vanes.deflection_max_rad;
    in.wind_I_mps = m.environment.wind.steady_I_mps;
    const double h = 0.01 / kSub;
    for (int s = 0; s < kSub; ++s) {
      StateVector k1, k2, k3, k4, tmp;
      Derivatives(x.data(), in, p, k1.data());
      for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
      Derivatives(tmp.data(), in, p, k2.data());
      for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
      Derivatives(tmp.data(), in, p, k3.data());
      for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + h * k3[i];
      Derivatives(tmp.data(), in, p, k4.data());
      for (int i = 0; i < kNumStates; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  const StateVector& y = sim.State();
  for (int i = kPos; i < kPos + 3; ++i) CHECK(y[i] == Approx(x[i]).margin(1e-6));
  for (int i = kVel; i < kVel + 3; ++i) CHECK(y[i] == Approx(x[i]).margin(1e-6));
  for (int i = kQuat; i < kQuat + 4; ++i) CHECK(y[i] == Approx(x[i]).margin(1e-8));
  for (int i = kRate; i < kRate + 3; ++i) CHECK(y[i] == Approx(x[i]).margin(1e-7));
  CHECK(y[kThrustGross] == Approx(x[kThrustGross]).margin(1e-5));
  CHECK(y[kMass] == Approx(x[kMass]).margin(1e-9));
  CHECK(sim.Truth().tilt_rad > 0.5 * kDegToRad);  // the manoeuvre did rotate the vehicle
}

TEST_CASE("thrust direction and vane moments follow the documented sign convention",
          "[vehicle_sim][model]") {
  const double d = 10.0 * kDegToRad;
  CHECK((ThrustDirectionBody(d, 0) - Vec3(std::cos(d), 0, -std::sin(d))).norm() < 1e-15);
  CHECK((ThrustDirectionBody(0, d) - Vec3(std::cos(d), std::sin(d), 0)).norm() < 1e-15);
  CHECK(ThrustDirectionBody(0.3, -0.2).norm() == Approx(1.0));
  SimMissionParams m = TestMission();
  m.initial.r_I_m = Vec3(50, 0, 0);
  m.initial.engine_running = true;
  m.initial.thrust_N = 600.0;
  VehicleSimulator sim(NoAero(TestVehicle()), m);
  RunTo(sim, kNsPerSecond, Cmd(600.0, 0.1, -0.05, 0.02));
  const TruthState& t = sim.Truth();
  const double T = t.thrust_N;
  const double loss = 0.05 * (0.1 * 0.1 + 0.05 * 0.05) / std::pow(30.0 * kDegToRad, 2);
  CHECK(T == Approx(600.0 * (1.0 - loss)).epsilon(1e-6));
  CHECK(t.moment_B_Nm[0] == Approx(0.05 * T * 0.02).epsilon(1e-4));
  CHECK(t.moment_B_Nm[1] == Approx(-0.6 * T * std::sin(0.1) * std::cos(-0.05)).epsilon(1e-4));
  CHECK(t.moment_B_Nm[2] == Approx(-0.6 * T * std::sin(-0.05)).epsilon(1e-4));
}

TEST_CASE("drag of a tilted vehicle splits into axial and lateral parts in body axes",
          "[vehicle_sim][check_case][aero]") {
  // Tilted 30 deg from Up towards East, moving East at 10 m/s in calm air, engine off, at the pad
  // (h = 0): the air velocity in B is R_IB^T v_I = (10 sin 30, 10 cos 30, 0) = (5, 8.66, 0) m/s.
  const VehicleParams v = TestVehicle();
  const ModelParams p = MakeModelParams(v, EnvironmentParams{}, DispersionParams{});
  const double th = 30.0 * kDegToRad, c = std::cos(th), s = std::sin(th);
  const Quat q = QuatFromAxisAngle(Vec3(0, 0, 1), th);
  REQUIRE((DcmBodyToInertial(q) * Vec3(1, 0, 0) - Vec3(c, s, 0)).norm() < 1e-15);  // x_B tilted East
  StateVector x{};
  x[kMass] = 61.6;
  x[kVel + 1] = 10.0;
  for (int i = 0; i < 4; ++i) x[kQuat + i] = q[i];
  ModelInput in;
  in.vane_max_rad = v.vanes.deflection_max_rad;
  StateVector xd{};
  ModelForces f;
  Derivatives(x.data(), in, p, xd.data(), &f);
  const double rho = 101325.0 / (287.05287 * 288.15);  // ISA sea level
  const double qv = 0.5 * rho * 10.0;                  // 1/2 rho |v_air|
  CHECK(f.v_air_B_mps[0] == Approx(10.0 * s).margin(1e-12));
  CHECK(f.v_air_B_mps[1] == Approx(10.0 * c).margin(1e-12));
  CHECK(f.aero_B_N[0] == Approx(-qv * 0.08 * 10.0 * s).epsilon(1e-12));   // axial: CdA_ax = 0.08
  CHECK(f.aero_B_N[1] == Approx(-qv * 0.45 * 10.0 * c).epsilon(1e-12));   // lateral: CdA_lat = 0.45
  CHECK(f.aero_B_N[2] == Approx(0.0).margin(1e-12));
  // In I: axial part along x_B = (c, s, 0), lateral part along y_B = (-s, c, 0).
  const Vec3 f_I = -qv * 10.0 * (0.08 * s * Vec3(c, s, 0) + 0.45 * c * Vec3(-s, c, 0));
  CHECK((xd[kVel + 1] - f_I[1] / 61.6) == Approx(0.0).margin(1e-12));
  CHECK((xd[kVel] - (f_I[0] / 61.6 - kG)) == Approx(0.0).margin(1e-12));
  // Drag at the CoP (l_P = 0.1 m above the CoM): M = l_P x_B x F_B.
  CHECK(f.moment_B_Nm[2] == Approx(0.1 * f.aero_B_N[1]).epsilon(1e-12));
}

TEST_CASE("ram drag pushes the vehicle along the crosswind, at the CoP (hand-computed)",
          "[vehicle_sim][check_case][aero]") {
  // Upright, at rest in a 5 m/s wind towards East, 600 N produced, no CdA: the air moves at
  // -5 m/s along y_B relative to the vehicle; F_ram = -k T v_air_perp = 600 x 5 / 450 = 6.67 N East.
  VehicleParams v = NoAero(TestVehicle());
  v.aero.ram_drag_s_per_m = 1.0 / 450.0;
  const ModelParams p = MakeModelParams(v, EnvironmentParams{}, DispersionParams{});
  StateVector x{};
  x[kMass] = 61.6;
  x[kPos] = 10.0;
  x[kQuat] = 1.0;
  x[kThrustGross] = 600.0;
  ModelInput in;
  in.thrust_target = ThrustTarget::kCommand;
  in.thrust_cmd_gross_N = 600.0;
  in.thrust_min_N = 130.0;
  in.thrust_max_N = 900.0;
  in.thrust_rate_max_Nps = 600.0;
  in.vane_max_rad = v.vanes.deflection_max_rad;
  in.wind_I_mps = Vec3(0.0, 5.0, 0.0);
  StateVector xd{};
  ModelForces f;
  Derivatives(x.data(), in, p, xd.data(), &f);
  CHECK(f.aero_B_N[0] == 0.0);
  CHECK(f.aero_B_N[1] == Approx(600.0 * 5.0 / 450.0).epsilon(1e-12));
  CHECK(f.aero_B_N[2] == 0.0);
  CHECK(xd[kVel + 1] == Approx(600.0 * 5.0 / 450.0 / 61.6).epsilon(1e-12));   // East
  CHECK(f.moment_B_Nm[2] == Approx(0.1 * 600.0 * 5.0 / 450.0).epsilon(1e-12)); // l_P x_B x F
  CHECK(xd[kVel] == Approx(600.0 / 61.6 - kG).epsilon(1e-12));  // no axial ram drag
}
