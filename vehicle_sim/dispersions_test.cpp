// Truth-model dispersions (mission `dispersions:`) and the initial heading: each key changes what it
// must (hand-computed expectations), nominal values change nothing, bad values are load errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "common/math/rotation.hpp"
#include "vehicle_sim/sim_mission.hpp"
#include "vehicle_sim/test_support/sim_fixture.hpp"
#include "vehicle_sim/vehicle_model.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

using namespace fsvf;
using namespace fsvf::vsim;
using namespace fsvf::vsim::test;

namespace {

const std::string kDir = std::string(FSVF_SOURCE_DIR) + "/vehicle_sim/test_data/";

ModelParams Params(const DispersionParams& d) {
  return MakeModelParams(TestVehicle(), EnvironmentParams{}, d);
}

std::string OverrideError(const std::string& key, const std::string& value) {
  try {
    (void)LoadSimMission(kDir + "valid_dispersed_triple.yaml", "",
                         {ParseOverride(key + "=" + value)});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("nominal dispersions leave the vehicle file's model unchanged", "[vehicle_sim][dispersions]") {
  const VehicleParams v = TestVehicle();
  const ModelParams p = Params(DispersionParams{});
  CHECK(p.cd_area_axial_m2 == v.aero.cd_area_axial_m2);
  CHECK(p.cd_area_lateral_m2 == v.aero.cd_area_lateral_m2);
  CHECK(p.lever_thrust_m == v.engine.lever_thrust_m);
  CHECK(p.lever_pressure_m == v.aero.lever_pressure_m);
  CHECK(p.inertia_kgm2 == v.mass.inertia_diag_kgm2);
  CHECK(p.alpha_s_per_m == v.engine.alpha_s_per_m);
  CHECK(p.engine_tau_s == v.engine.time_constant_s);
  CHECK(p.vane_tau_s == v.vanes.time_constant_s);
  CHECK(p.thrust_efficiency == 1.0);
}

TEST_CASE("cd_axial_scale and cd_lateral_scale multiply on top of drag_scale",
          "[vehicle_sim][dispersions][aero]") {
  DispersionParams d;
  d.drag_scale = 2.0;
  d.cd_axial_scale = 1.5;
  d.cd_lateral_scale = 0.5;
  const ModelParams p = Params(d);
  CHECK(p.cd_area_axial_m2 == Approx(0.08 * 2.0 * 1.5).epsilon(1e-15));
  CHECK(p.cd_area_lateral_m2 == Approx(0.45 * 2.0 * 0.5).epsilon(1e-15));
  // Upright in a 10 m/s air flow along Up and East: each part scales with its own CdA.
  StateVector x{};
  x[kMass] = 61.6;
  x[kQuat] = 1.0;
  x[kVel] = 10.0;
  x[kVel + 1] = 10.0;
  ModelInput in;
  in.vane_max_rad = 0.5;
  StateVector xd{};
  ModelForces f;
  Derivatives(x.data(), in, p, xd.data(), &f);
  const double qv = 0.5 * f.density_kgpm3 * std::sqrt(200.0);
  CHECK(f.aero_B_N[0] == Approx(-qv * 0.24 * 10.0).epsilon(1e-12));
  CHECK(f.aero_B_N[1] == Approx(-qv * 0.45 * 10.0).epsilon(1e-12));
}

TEST_CASE("com_offset_m moves the CoM along x_B: thrust lever up, pressure lever down",
          "[vehicle_sim][dispersions]") {
  DispersionParams d;
  d.com_offset_m = 0.1;
  d.cop_offset_m = 0.05;
  const ModelParams p = Params(d);
  CHECK(p.lever_thrust_m == Approx(0.6 + 0.1).epsilon(1e-15));
  CHECK(p.lever_pressure_m == Approx(0.1 + 0.05 - 0.1).margin(1e-15));
  // Vane moment with the longer lever: M_y = -l_T T sin(dp) (eq. 8, 16), aero moment l_P F_lat.
  StateVector x{};
  x[kMass] = 61.6;
  x[kQuat] = 1.0;
  x[kThrustGross] = 600.0;
  x[kVanePitch] = 0.1;
  x[kVel + 2] = 10.0;  // moving North: lateral drag along -z_B
  ModelInput in;
  in.vane_max_rad = 0.5;
  StateVector xd{};
  ModelForces f;
  Derivatives(x.data(), in, p, xd.data(), &f);
  CHECK(f.moment_B_Nm[1] ==
        Approx(-0.7 * f.thrust_N * std::sin(0.1) - 0.05 * f.aero_B_N[2]).epsilon(1e-12));
}

TEST_CASE("inertia_scale divides the angular acceleration", "[vehicle_sim][dispersions]") {
  DispersionParams d;
  d.inertia_scale = 2.0;
  const ModelParams p = Params(d);
  CHECK(p.inertia_kgm2 == Vec3(2.4, 16.0, 16.0));
  StateVector x{};
  x[kMass] = 61.6;
  x[kQuat] = 1.0;
  x[kThrustGross] = 600.0;
  x[kVaneRoll] = 0.1;
  ModelInput in;
  in.vane_max_rad = 0.5;
  StateVector xd{};
  Derivatives(x.data(), in, p, xd.data());
  CHECK(xd[kRate] == Approx(0.05 * 600.0 * 0.1 / 2.4).epsilon(1e-12));  // k_roll T dr / (2 Ixx)
}

TEST_CASE("thrust_efficiency dispersion: produced = e x gross, hidden from the engine status",
          "[vehicle_sim][dispersions][engine]") {
  // The same meaning as the fault (produced per gross thrust) but not known on board: the engine
  // reports the nominal range and is asked for the command as gross thrust.
  SimMissionParams m = Airborne(700.0);
  m.dispersions.thrust_efficiency = 0.9;
  VehicleParams v = TestVehicle();
  v.aero.ram_drag_s_per_m = 0.0;
  VehicleSimulator sim(v, m);
  RunTo(sim, kNsPerSecond, Cmd(700.0));
  CHECK(sim.Truth().thrust_gross_N == Approx(700.0).margin(1e-9));
  CHECK(sim.Truth().thrust_N == Approx(630.0).margin(1e-9));
  CHECK(sim.Truth().efficiency == 0.9);
  const msg::SensorFrame s = sim.Sense();
  CHECK(s.thrust_min_N == 130.0);
  CHECK(s.thrust_max_N == 900.0);
  CHECK(s.thrust_N == Approx(630.0).margin(1e-9));  // the thrust measurement sees the truth
  CHECK(sim.Truth().mass_kg == Approx(61.6 - 4.0e-5 * 700.0).epsilon(1e-12));  // fuel from gross
  // With a reported fault on top, the command is produced thrust at the reported efficiency only.
  FaultParams f;
  f.type = FaultType::kThrustEfficiency;
  f.t_s = 0.0;
  f.efficiency = 0.8;
  m.faults = {f};
  m.initial.thrust_N = 700.0 / 0.8;
  VehicleSimulator sim2(v, m);
  RunTo(sim2, kNsPerSecond, Cmd(700.0));
  CHECK(sim2.Truth().thrust_gross_N == Approx(875.0).margin(1e-9));
  CHECK(sim2.Truth().thrust_N == Approx(0.9 * 700.0).margin(1e-9));
  CHECK(sim2.Sense().thrust_max_N == Approx(720.0));
}

TEST_CASE("tsfc_scale multiplies the fuel flow per thrust", "[vehicle_sim][dispersions][engine]") {
  SimMissionParams m = Airborne(800.0);
  m.dispersions.tsfc_scale = 1.5;
  VehicleSimulator sim(TestVehicle(), m);
  CHECK(sim.Model().alpha_s_per_m == Approx(1.5 * 4.0e-5).epsilon(1e-15));
  RunTo(sim, kNsPerSecond, Cmd(800.0));
  CHECK(sim.Truth().mass_kg == Approx(61.6 - 1.5 * 4.0e-5 * 800.0).epsilon(1e-12));
  CHECK(sim.Truth().thrust_N == Approx(800.0).margin(1e-9));  // thrust unchanged
}

TEST_CASE("engine_tau_scale and vane_tau_scale stretch the actuator lags",
          "[vehicle_sim][dispersions][engine]") {
  SimMissionParams m = Airborne(600.0);
  m.environment.gravity_mps2 = 0.0;
  m.dispersions.engine_tau_scale = 2.0;
  m.dispersions.vane_tau_scale = 2.0;
  VehicleParams v = TestVehicle();
  v.aero = {0.0, 0.0, 0.0, 0.1};
  VehicleSimulator sim(v, m);
  // Steps of 1 deg of vane and 100 N of thrust: both below their rate limits, pure lags.
  const double dp = 1.0 * kDegToRad;
  RunTo(sim, 5 * kDt, Cmd(700.0, dp));
  CHECK(sim.State()[kVanePitch] == Approx(dp * (1.0 - std::exp(-0.05 / 0.06))).epsilon(1e-7));
  CHECK(sim.Truth().thrust_gross_N ==
        Approx(700.0 - 100.0 * std::exp(-0.05 / 0.7)).epsilon(1e-9));
}

TEST_CASE("sensor_bias_scale multiplies every sensor bias", "[vehicle_sim][dispersions][sensors]") {
  SimMissionParams m = Airborne(620.0);
  m.sensors.position_bias_m = Vec3(0.1, -0.2, 0.3);
  m.sensors.velocity_bias_mps = Vec3(0.01, 0.02, -0.03);
  m.sensors.attitude_bias_rad = Vec3(0.002, 0.0, 0.0);
  m.sensors.rate_bias_radps = Vec3(0.0, 0.001, -0.002);
  m.sensors.mass_bias_kg = 0.4;
  m.sensors.thrust_bias_N = 5.0;
  m.dispersions.sensor_bias_scale = 2.5;
  VehicleSimulator sim(TestVehicle(), m);
  const msg::SensorFrame f = sim.Sense();  // no noise configured: truth + 2.5 x bias
  for (int i = 0; i < 3; ++i) {
    CHECK(f.r_I_m[i] == Approx(sim.Truth().r_I_m[i] + 2.5 * m.sensors.position_bias_m[i]));
    CHECK(f.v_I_mps[i] == Approx(2.5 * m.sensors.velocity_bias_mps[i]).margin(1e-15));
    CHECK(f.w_B_radps[i] == Approx(2.5 * m.sensors.rate_bias_radps[i]).margin(1e-15));
  }
  CHECK(2.0 * f.q_BI[1] == Approx(std::sin(0.5 * 0.005) * 2.0).epsilon(1e-12));  // 2.5 x 2 mrad roll
  CHECK(f.mass_kg == Approx(61.6 + 2.5 * 0.4));
  CHECK(f.thrust_N == Approx(620.0 + 2.5 * 5.0));
}

TEST_CASE("initial heading_deg turns the upright vehicle about Up", "[vehicle_sim][config]") {
  const LoadedMission lm = LoadSimMission(kDir + "valid_dispersed_triple.yaml");
  const SimMissionParams& m = lm.mission;
  CHECK(m.initial.heading_rad == Approx(30.0 * kDegToRad));
  VehicleSimulator sim(lm.vehicle, m);
  const Mat3 R_IB = DcmBodyToInertial(sim.Truth().q_BI);
  const double c = std::cos(30.0 * kDegToRad), s = std::sin(30.0 * kDegToRad);
  CHECK((R_IB * Vec3(1, 0, 0) - Vec3(1, 0, 0)).norm() < 1e-15);  // still upright
  CHECK((R_IB * Vec3(0, 1, 0) - Vec3(0, c, s)).norm() < 1e-15);  // y_B from East towards North
  CHECK(sim.Truth().tilt_rad == Approx(0.0).margin(1e-7));
}

TEST_CASE("every dispersion key and engine_out load from a mission file", "[vehicle_sim][config]") {
  const LoadedMission lm = LoadSimMission(kDir + "valid_dispersed_triple.yaml");
  const DispersionParams& d = lm.mission.dispersions;
  CHECK(d.drag_scale == 2.0);
  CHECK(d.cd_axial_scale == 1.5);
  CHECK(d.cd_lateral_scale == 0.5);
  CHECK(d.cop_offset_m == 0.05);
  CHECK(d.com_offset_m == 0.1);
  CHECK(d.inertia_scale == 1.25);
  CHECK(d.engine_tau_scale == 2.0);
  CHECK(d.thrust_efficiency == 0.9);
  CHECK(d.tsfc_scale == 1.5);
  CHECK(d.vane_tau_scale == 2.0);
  CHECK(d.sensor_noise_scale == 3.0);
  CHECK(d.sensor_bias_scale == 0.5);
  REQUIRE(lm.mission.faults.size() == 1);
  CHECK(lm.mission.faults[0].type == FaultType::kEngineOut);
  CHECK(lm.mission.faults[0].t_s == 20.0);
  // A mission without the section records every nominal value in the resolved tree.
  const LoadedMission plain = LoadSimMission(kDir + "valid_mission.yaml");
  const std::string text = plain.mission_root.ResolvedText();
  CHECK(text.find("dispersions:") != std::string::npos);
  CHECK(text.find("thrust_efficiency: 1") != std::string::npos);
  CHECK(text.find("sensor_bias_scale: 1") != std::string::npos);
}

TEST_CASE("bad dispersion values are load errors naming the key and the range",
          "[vehicle_sim][config][dispersions]") {
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> cases = {
      {{"dispersions.cd_axial_scale", "-0.1"}, "value -0.10000000000000001 out of range [0, 10]"},
      {{"dispersions.cd_lateral_scale", "11"}, "value 11 out of range [0, 10]"},
      {{"dispersions.com_offset_m", "0.6"}, "value 0.59999999999999998 out of range [-0.5, 0.5]"},
      {{"dispersions.inertia_scale", "0"}, "value 0 out of range (0, 10]"},
      {{"dispersions.thrust_efficiency", "0"}, "value 0 out of range (0, 1.2]"},
      {{"dispersions.thrust_efficiency", "1.25"}, "value 1.25 out of range (0, 1.2]"},
      {{"dispersions.tsfc_scale", "0"}, "value 0 out of range (0, 10]"},
      {{"dispersions.vane_tau_scale", "-1"}, "value -1 out of range (0, 10]"},
      {{"dispersions.sensor_bias_scale", "-1"}, "value -1 out of range [0, 100]"},
      {{"dispersions.tsfc_scale", ".nan"}, "must be finite, got '.nan'"},
      {{"initial.heading_deg", "400"}, "value 400 out of range [-360, 360]"},
  };
  for (const auto& [kv, reason] : cases) {
    const auto& [key, value] = kv;
    INFO(key << "=" << value);
    CHECK(OverrideError(key, value) == "--set " + key + "=" + value + ": " + key + ": " + reason);
  }
}
