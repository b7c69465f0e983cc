#include "flight_sw/control/control_params.hpp"

#include <string>

#include <catch2/catch.hpp>

#include "flight_sw/test_support/dtv_sim_fixture.hpp"
#include "flight_sw/control/controller.hpp"

using namespace fsvf;
using namespace fsvf::control;

TEST_CASE("control section: defaults when empty, values read with units", "[control][params]") {
  ConfigNode empty = ConfigNode::LoadString("{}", "empty.yaml");
  const ControlParams d = ParseControlParams(empty);
  CHECK(d.tilt_max_rad == Approx(25.0 * kDegToRad));
  CHECK(d.drag_feedforward);

  ConfigNode n = ConfigNode::LoadString(
      "position_horizontal: {r_scale_m: 2.0, v_scale_mps: 1.5, a_scale_mps2: 0.5}\n"
      "attitude_tilt: {angle_scale_deg: 10, rate_scale_dps: 45, torque_scale_Nm: 20}\n"
      "tilt_max_deg: 20\n"
      "horizontal_closing_speed_max_mps: 6\n"
      "drag_feedforward: false\n",
      "mission.yaml");
  const ControlParams p = ParseControlParams(n);
  CHECK(p.horizontal.r_scale_m == 2.0);
  CHECK(p.horizontal.v_scale_mps == 1.5);
  CHECK(p.horizontal.a_scale_mps2 == 0.5);
  CHECK(p.vertical.a_scale_mps2 == d.vertical.a_scale_mps2);
  CHECK(p.tilt.angle_scale_rad == Approx(10.0 * kDegToRad));
  CHECK(p.tilt.rate_scale_radps == Approx(45.0 * kDegToRad));
  CHECK(p.tilt.torque_scale_Nm == 20.0);
  CHECK(p.tilt_max_rad == Approx(20.0 * kDegToRad));
  CHECK_FALSE(p.drag_feedforward);
  CHECK(p.horizontal_closing_speed_max_mps == 6.0);
  CHECK(p.vertical_closing_speed_max_mps == d.vertical_closing_speed_max_mps);
}

TEST_CASE("control section: unknown keys and bad values are rejected with file:line:col",
          "[control][params]") {
  {
    ConfigNode n = ConfigNode::LoadString("tilt_max_deg: 20\ntilt_maxx_deg: 3\n", "m.yaml");
    try {
      (void)ParseControlParams(n);
      FAIL("no error");
    } catch (const ConfigError& e) {
      const std::string w = e.what();
      CHECK(w.find("m.yaml:2:") != std::string::npos);
      CHECK(w.find("tilt_maxx_deg") != std::string::npos);
    }
  }
  {
    ConfigNode n = ConfigNode::LoadString("position_vertical:\n  r_scale_m: -1\n", "m.yaml");
    try {
      (void)ParseControlParams(n);
      FAIL("no error");
    } catch (const ConfigError& e) {
      const std::string w = e.what();
      CHECK(w.find("m.yaml:2:") != std::string::npos);
      CHECK(w.find("r_scale_m") != std::string::npos);
    }
  }
  {
    ConfigNode n = ConfigNode::LoadString("attitude_roll: {torque_Nm: 3}\n", "m.yaml");
    CHECK_THROWS_AS(ParseControlParams(n), ConfigError);
  }
}

TEST_CASE("controller construction rejects a bad design model or period", "[control][params]") {
  VehicleParams p = testsim::DtvParams();
  ControlParams c;
  CHECK_NOTHROW(Controller(p, c));
  c.period_s = 0.0;
  CHECK_THROWS_AS(Controller(p, c), ConfigError);
  c = ControlParams{};
  p.mass.inertia_diag_kgm2.y() = 0.0;
  CHECK_THROWS_AS(Controller(p, c), ConfigError);
  p = testsim::DtvParams();
  p.engine.lever_thrust_m = 0.0;
  CHECK_THROWS_AS(Controller(p, c), ConfigError);
}

TEST_CASE("control section: the disturbance observer's keys", "[control][params][disturbance]") {
  ConfigNode n = ConfigNode::LoadString(
      "disturbance_observer: {enabled: false, bandwidth_radps: 0.7, max_horizontal_mps2: 2.5,\n"
      "                       max_vertical_mps2: 1.5, liftoff_height_m: 0.3}\n",
      "m.yaml");
  const ControlParams p = ParseControlParams(n);
  CHECK_FALSE(p.disturbance_observer.enabled);
  CHECK(p.disturbance_observer.bandwidth_radps == 0.7);
  CHECK(p.disturbance_observer.max_horizontal_mps2 == 2.5);
  CHECK(p.disturbance_observer.max_vertical_mps2 == 1.5);
  CHECK(p.disturbance_observer.liftoff_height_m == 0.3);
  const ControlParams d;
  CHECK(d.disturbance_observer.enabled);
  CHECK(d.disturbance_observer.bandwidth_radps == 1.5);
  for (const char* bad : {"disturbance_observer:\n  bandwidth_radps: 0\n",
                          "disturbance_observer:\n  bandwidth_radps: 6\n",
                          "disturbance_observer:\n  max_vertical_mps2: -1\n",
                          "disturbance_observer:\n  bandwith_radps: 1\n"}) {
    ConfigNode b = ConfigNode::LoadString(bad, "m.yaml");
    try {
      (void)ParseControlParams(b);
      FAIL("no error for " << bad);
    } catch (const ConfigError& e) {
      CHECK(std::string(e.what()).find("m.yaml:2:") != std::string::npos);
    }
  }
  // The bandwidth must stay well below the G&C rate (checked with the period set).
  ControlParams c;
  c.period_s = 0.2;
  c.disturbance_observer.bandwidth_radps = 5.0;
  CHECK_THROWS_AS(ValidateControlParams(c), ConfigError);
}

TEST_CASE("control section: the touchdown attitude's keys", "[control][params][touchdown]") {
  ConfigNode n = ConfigNode::LoadString(
      "touchdown_attitude: {enabled: false, tilt_max_deg: 4, height_m: 0.2, ramp_deg_per_m: 12,\n"
      "                     offset_m: 0.8, offset_ramp_deg_per_m: 5}\n",
      "m.yaml");
  const ControlParams p = ParseControlParams(n);
  CHECK_FALSE(p.touchdown_attitude.enabled);
  CHECK(p.touchdown_attitude.tilt_max_rad == Approx(4.0 * kDegToRad).epsilon(1e-15));
  CHECK(p.touchdown_attitude.height_m == 0.2);
  CHECK(p.touchdown_attitude.ramp_rad_per_m == Approx(12.0 * kDegToRad).epsilon(1e-15));
  CHECK(p.touchdown_attitude.offset_m == 0.8);
  CHECK(p.touchdown_attitude.offset_ramp_rad_per_m == Approx(5.0 * kDegToRad).epsilon(1e-15));
  const ControlParams d;
  CHECK(d.touchdown_attitude.enabled);
  CHECK(d.touchdown_attitude.tilt_max_rad == Approx(3.5 * kDegToRad).epsilon(1e-15));
  for (const char* bad : {"touchdown_attitude:\n  tilt_max_deg: 0\n",
                          "touchdown_attitude:\n  tilt_max_deg: 31\n",
                          "touchdown_attitude:\n  height_m: -1\n",
                          "touchdown_attitude:\n  ramp_deg_per_m: -2\n",
                          "touchdown_attitude:\n  tilt_deg: 3\n"}) {
    ConfigNode b = ConfigNode::LoadString(bad, "m.yaml");
    try {
      (void)ParseControlParams(b);
      FAIL("no error for " << bad);
    } catch (const ConfigError& e) {
      CHECK(std::string(e.what()).find("m.yaml:2:") != std::string::npos);
    }
  }
}
