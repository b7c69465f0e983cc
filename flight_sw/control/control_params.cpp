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
}

}  // namespace fsvf::control
