#include "flight_sw/control/control_params.hpp"

#include <cmath>
#include <string>

namespace fsvf::control {

namespace {

PositionLqrScales ParsePosition(ConfigNode& parent, const std::string& key,
                                const PositionLqrScales& d) {
  PositionLqrScales s = d;
  if (auto n = parent.OptionalChild(key)) {
    s.r_scale_m = n->Number("r_scale_m", d.r_scale_m, Range::Positive());
    s.v_scale_mps = n->Number("v_scale_mps", d.v_scale_mps, Range::Positive());
    s.a_scale_mps2 = n->Number("a_scale_mps2", d.a_scale_mps2, Range::Positive());
    n->Finish();
  }
  return s;
}

AttitudeLqrScales ParseAttitude(ConfigNode& parent, const std::string& key,
                                const AttitudeLqrScales& d) {
  AttitudeLqrScales s = d;
  if (auto n = parent.OptionalChild(key)) {
    s.angle_scale_rad =
        n->Number("angle_scale_deg", d.angle_scale_rad * kRadToDeg, Range::Positive()) * kDegToRad;
    s.rate_scale_radps =
        n->Number("rate_scale_dps", d.rate_scale_radps * kRadToDeg, Range::Positive()) * kDegToRad;
    s.torque_scale_Nm = n->Number("torque_scale_Nm", d.torque_scale_Nm, Range::Positive());
    n->Finish();
  }
  return s;
}

DisturbanceObserverParams ParseObserver(ConfigNode& parent, const DisturbanceObserverParams& d) {
  DisturbanceObserverParams o = d;
  if (auto n = parent.OptionalChild("disturbance_observer")) {
    o.enabled = n->Bool("enabled", d.enabled);
    o.bandwidth_radps = n->Number("bandwidth_radps", d.bandwidth_radps, Range{0.0, 5.0, true, false});
    o.max_horizontal_mps2 =
        n->Number("max_horizontal_mps2", d.max_horizontal_mps2, Range::Between(0.0, 20.0));
    o.max_vertical_mps2 =
        n->Number("max_vertical_mps2", d.max_vertical_mps2, Range::Between(0.0, 20.0));
    o.liftoff_height_m = n->Number("liftoff_height_m", d.liftoff_height_m, Range::Between(0.0, 10.0));
    o.thrust_gain_time_constant_s = n->Number(
        "thrust_gain_time_constant_s", d.thrust_gain_time_constant_s, Range::Between(0.0, 100.0));
    n->Finish();
  }
  return o;
}

TouchdownAttitudeParams ParseTouchdown(ConfigNode& parent, const TouchdownAttitudeParams& d) {
  TouchdownAttitudeParams t = d;
  if (auto n = parent.OptionalChild("touchdown_attitude")) {
    t.enabled = n->Bool("enabled", d.enabled);
    t.tilt_max_rad =
        n->Number("tilt_max_deg", d.tilt_max_rad * kRadToDeg, Range{0.0, 30.0, true, false}) *
        kDegToRad;
    t.height_m = n->Number("height_m", d.height_m, Range::Between(0.0, 20.0));
    t.ramp_rad_per_m =
        n->Number("ramp_deg_per_m", d.ramp_rad_per_m * kRadToDeg, Range::Between(0.0, 90.0)) *
        kDegToRad;
    t.offset_m = n->Number("offset_m", d.offset_m, Range::Between(0.0, 100.0));
    t.offset_ramp_rad_per_m = n->Number("offset_ramp_deg_per_m",
                                        d.offset_ramp_rad_per_m * kRadToDeg,
                                        Range::Between(0.0, 90.0)) *
                              kDegToRad;
    n->Finish();
  }
  return t;
}

TouchdownGateParams ParseGate(ConfigNode& parent, const TouchdownGateParams& d) {
  TouchdownGateParams g = d;
  if (auto n = parent.OptionalChild("touchdown_gate")) {
    auto deg = [&](const char* key, double d_rad, double max_deg) {
      return n->Number(key, d_rad * kRadToDeg, Range{0.0, max_deg, true, false}) * kDegToRad;
    };
    g.enabled = n->Bool("enabled", d.enabled);
    g.height_m = n->Number("height_m", d.height_m, Range::Between(0.0, 20.0));
    g.commit_height_m = n->Number("commit_height_m", d.commit_height_m, Range::Between(0.0, 20.0));
    g.tilt_close_rad = deg("tilt_close_deg", d.tilt_close_rad, 30.0);
    g.tilt_open_rad = deg("tilt_open_deg", d.tilt_open_rad, 30.0);
    g.rate_close_radps = deg("rate_close_dps", d.rate_close_radps, 180.0);
    g.rate_open_radps = deg("rate_open_dps", d.rate_open_radps, 180.0);
    g.offset_close_m = n->Number("offset_close_m", d.offset_close_m, Range{0.0, 100.0, true, false});
    g.offset_open_m = n->Number("offset_open_m", d.offset_open_m, Range{0.0, 100.0, true, false});
    g.speed_close_mps = n->Number("speed_close_mps", d.speed_close_mps, Range{0.0, 20.0, true, false});
    g.speed_open_mps = n->Number("speed_open_mps", d.speed_open_mps, Range{0.0, 20.0, true, false});
    g.recover_s = n->Number("recover_s", d.recover_s, Range::Between(0.0, 60.0));
    g.hold_max_s = n->Number("hold_max_s", d.hold_max_s, Range::Between(0.0, 600.0));
    g.climb_rate_mps = n->Number("climb_rate_mps", d.climb_rate_mps, Range::Between(0.0, 2.0));
    g.climb_below_m = n->Number("climb_below_m", d.climb_below_m, Range::Between(0.0, 20.0));
    n->Finish();
  }
  return g;
}

}  // namespace

ControlParams ParseControlParams(ConfigNode& node) {
  ControlParams p;
  p.horizontal = ParsePosition(node, "position_horizontal", p.horizontal);
  p.vertical = ParsePosition(node, "position_vertical", p.vertical);
  p.tilt = ParseAttitude(node, "attitude_tilt", p.tilt);
  p.roll = ParseAttitude(node, "attitude_roll", p.roll);
  p.tilt_max_rad =
      node.Number("tilt_max_deg", p.tilt_max_rad * kRadToDeg, Range{0.0, 80.0, true, false}) *
      kDegToRad;
  p.horizontal_closing_speed_max_mps = node.Number(
      "horizontal_closing_speed_max_mps", p.horizontal_closing_speed_max_mps, Range::Positive());
  p.vertical_closing_speed_max_mps = node.Number(
      "vertical_closing_speed_max_mps", p.vertical_closing_speed_max_mps, Range::Positive());
  p.drag_feedforward = node.Bool("drag_feedforward", p.drag_feedforward);
  p.aero_moment_feedforward = node.Bool("aero_moment_feedforward", p.aero_moment_feedforward);
  p.air_density_kgpm3 = node.Number("air_density_kgpm3", p.air_density_kgpm3, Range::NonNegative());
  p.gravity_mps2 = node.Number("gravity_mps2", p.gravity_mps2, Range::Positive());
  p.disturbance_observer = ParseObserver(node, p.disturbance_observer);
  p.touchdown_attitude = ParseTouchdown(node, p.touchdown_attitude);
  p.touchdown_gate = ParseGate(node, p.touchdown_gate);
  node.Finish();
  return p;
}

void ValidateControlParams(const ControlParams& p) {
  auto pos = [](double x) { return std::isfinite(x) && x > 0.0; };
  auto fail = [](const std::string& what) { throw ConfigError("control: " + what); };
  if (!pos(p.period_s)) fail("period_s must be > 0");
  for (const PositionLqrScales* s : {&p.horizontal, &p.vertical}) {
    if (!pos(s->r_scale_m) || !pos(s->v_scale_mps) || !pos(s->a_scale_mps2)) {
      fail("position LQR scales must be > 0");
    }
  }
  for (const AttitudeLqrScales* s : {&p.tilt, &p.roll}) {
    if (!pos(s->angle_scale_rad) || !pos(s->rate_scale_radps) || !pos(s->torque_scale_Nm)) {
      fail("attitude LQR scales must be > 0");
    }
  }
  if (!(p.tilt_max_rad > 0.0 && p.tilt_max_rad < 80.0 * kDegToRad)) fail("tilt_max in (0, 80) deg");
  if (!pos(p.horizontal_closing_speed_max_mps) || !pos(p.vertical_closing_speed_max_mps)) {
    fail("closing speed limits must be > 0");
  }
  if (!(std::isfinite(p.air_density_kgpm3) && p.air_density_kgpm3 >= 0.0)) fail("air density < 0");
  if (!pos(p.gravity_mps2)) fail("gravity_mps2 must be > 0");
  const DisturbanceObserverParams& o = p.disturbance_observer;
  // Above ~5 rad/s the filter would reach into the attitude loop's band (6.7-7.3 rad/s).
  if (!(pos(o.bandwidth_radps) && o.bandwidth_radps <= 5.0)) {
    fail("disturbance_observer.bandwidth_radps in (0, 5]");
  }
  if (!(o.bandwidth_radps * p.period_s <= 0.5)) {
    fail("disturbance_observer.bandwidth_radps * period_s must be <= 0.5");
  }
  for (const double b : {o.max_horizontal_mps2, o.max_vertical_mps2, o.liftoff_height_m,
                         o.thrust_gain_time_constant_s}) {
    if (!(std::isfinite(b) && b >= 0.0)) fail("disturbance_observer bounds must be >= 0");
  }
  const TouchdownAttitudeParams& t = p.touchdown_attitude;
  if (!(t.tilt_max_rad > 0.0 && t.tilt_max_rad <= 30.0 * kDegToRad)) {
    fail("touchdown_attitude.tilt_max_deg in (0, 30]");
  }
  for (const double b : {t.height_m, t.ramp_rad_per_m, t.offset_m, t.offset_ramp_rad_per_m}) {
    if (!(std::isfinite(b) && b >= 0.0)) fail("touchdown_attitude heights, offsets, ramps must be >= 0");
  }
  const TouchdownGateParams& g = p.touchdown_gate;
  for (const double b : {g.height_m, g.commit_height_m, g.recover_s, g.hold_max_s, g.climb_rate_mps, g.climb_below_m}) {
    if (!(std::isfinite(b) && b >= 0.0)) fail("touchdown_gate heights, times, climb must be >= 0");
  }
  // Hysteresis: a gate that could reopen at once at its close level would chatter.
  if (!(g.tilt_open_rad > 0.0 && g.tilt_open_rad <= g.tilt_close_rad) ||
      !(g.rate_open_radps > 0.0 && g.rate_open_radps <= g.rate_close_radps) ||
      !(g.offset_open_m > 0.0 && g.offset_open_m <= g.offset_close_m) ||
      !(g.speed_open_mps > 0.0 && g.speed_open_mps <= g.speed_close_mps)) {
    fail("touchdown_gate: each *_open threshold must be in (0, its *_close threshold]");
  }
  if (g.enabled && !(g.commit_height_m < g.height_m)) {
    fail("touchdown_gate.commit_height_m must be < height_m");
  }
  // A climb up to the gate's height would end the hold by leaving the gate.
  if (g.enabled && g.climb_rate_mps > 0.0 && !(g.climb_below_m < g.height_m)) {
    fail("touchdown_gate.climb_below_m must be < height_m");
  }
}

}  // namespace fsvf::control
