#pragma once
// Control parameters: the `control:` sub-section of `flight_sw:` in the mission file.
//
// LQR weights are given as Bryson scales (the largest acceptable excursion of each state and input),
// so every weight carries a unit: Q = diag(1/r_scale^2, 1/v_scale^2), R = 1/u_scale^2. The gains are
// then computed from the design model by solving the discrete Riccati equation at the G&C period.
#include "common/config/config_node.hpp"
#include "common/math/types.hpp"

namespace fsvf::control {

/// Bryson scales of one translational axis (double integrator, input = acceleration).
struct PositionLqrScales {
  double r_scale_m = 1.0;
  double v_scale_mps = 1.0;
  double a_scale_mps2 = 1.0;
};

/// Bryson scales of one rotational axis (double integrator, input = torque through the inertia).
struct AttitudeLqrScales {
  double angle_scale_rad = 5.0 * kDegToRad;
  double rate_scale_radps = 30.0 * kDegToRad;
  double torque_scale_Nm = 40.0;
};

/// Disturbance observer of the position loop (docs/control.md): a steady-state Kalman filter per I axis
/// on v' = a_model + d, d' = white noise, driven by the measured velocity and the force the vehicle
/// produces (measured thrust through the commanded vanes along the measured attitude, + predicted
/// drag). Its estimate d is subtracted in the feed-forward, so a persistent unmodelled force (wind not
/// passed in, mass or drag error) leaves no steady-state error. Gains from the dual Riccati equation
/// with the noise ratio that puts the filter's poles at bandwidth_radps (Butterworth, zeta 0.71).
struct DisturbanceObserverParams {
  bool enabled = true;
  double bandwidth_radps = 1.5;       ///< continuous-equivalent natural frequency of the filter
  double max_horizontal_mps2 = 4.0;   ///< bound on |d| East-North (tan 25 deg g = 4.6 m/s^2)
  double max_vertical_mps2 = 3.0;     ///< bound on |d| Up
  /// The estimate runs once the vehicle is this far above where control started (on the pad, the
  /// ground reaction would be taken for a disturbance); held at zero until then.
  double liftoff_height_m = 0.5;
  /// Thrust gain (produced / commanded, e.g. a hidden efficiency loss): the measured thrust is
  /// compared with the design engine's response to the commands (lag, rate limit) and the ratio
  /// filtered with this time constant; commands are divided by it. The observer above cannot see
  /// such a loss (its input is the measured thrust). 0: off.
  double thrust_gain_time_constant_s = 2.0;
};

/// Touchdown attitude (docs/control.md): below a height above the landing pad the body tilt the
/// position loop may command is capped, so that the vehicle touches down upright in wind and
/// turbulence (the pass criterion is 5 deg); the position loop then accepts a small drift in a gust
/// instead of leaning into it. The cap is tilt_max_rad at and below height_m and grows by
/// ramp_rad_per_m above it (a cone in height: the attitude is brought down progressively, within the
/// attitude loop's bandwidth, not stepped; tuned for the 0.5 m/s landing descent). It also grows by
/// offset_ramp_rad_per_m per metre of horizontal position error beyond offset_m: far from the pad
/// (an emergency landing still flying to it) reaching the pad comes first.
struct TouchdownAttitudeParams {
  bool enabled = true;
  double tilt_max_rad = 3.5 * kDegToRad;            ///< body-tilt cap at and below height_m
  double height_m = 0.3;                            ///< height above the pad of the cap's floor
  double ramp_rad_per_m = 15.0 * kDegToRad;         ///< growth of the cap per metre above height_m
  double offset_m = 0.6;                            ///< horizontal error the cap is kept up to
  double offset_ramp_rad_per_m = 10.0 * kDegToRad;  ///< growth per metre of error beyond offset_m
};

/// Touchdown gate (docs/control.md, touchdown_gate.hpp): below height_m above the pad, the descent
/// stops while the vehicle is pushed (any of tilt, angular rate, horizontal position error and
/// horizontal speed above its *_close threshold) and resumes after recover_s with all of them below
/// their *_open thresholds (hysteresis); no hold starts below commit_height_m; at most hold_max_s of holds per landing (fuel), then it
/// lands anyway. While holding, the touchdown tilt cap is evaluated at height_m (the vehicle may
/// lean into the gust: it is not touching down) and below climb_below_m it climbs at climb_rate_mps.
struct TouchdownGateParams {
  bool enabled = true;
  double height_m = 2.0;                         ///< the gate acts below this height above the pad
  /// No hold starts below this height (the landing is committed): stopping a 0.5 m/s descent takes
  /// ~0.2 m, a hold begun lower touches down slowly and leaning.
  double commit_height_m = 0.5;
  double tilt_close_rad = 10.0 * kDegToRad;
  double tilt_open_rad = 7.0 * kDegToRad;
  double rate_close_radps = 10.0 * kDegToRad;
  double rate_open_radps = 5.0 * kDegToRad;
  double offset_close_m = 0.5;
  double offset_open_m = 0.3;
  double speed_close_mps = 0.4;
  double speed_open_mps = 0.2;
  double recover_s = 1.0;                        ///< steady this long before the descent resumes
  double hold_max_s = 10.0;                      ///< total hold time of one landing
  double climb_rate_mps = 0.3;                   ///< climb while holding below climb_below_m
  double climb_below_m = 1.0;
};

struct ControlParams {
  double period_s = 0.01;   ///< G&C period (set by the caller from the top-level gnc_rate_hz)
  PositionLqrScales horizontal{1.0, 1.0, 1.0};   ///< East and North axes
  PositionLqrScales vertical{1.0, 1.0, 1.5};     ///< Up axis
  AttitudeLqrScales tilt{5.0 * kDegToRad, 30.0 * kDegToRad, 40.0};  ///< body y and z (pitch, yaw)
  AttitudeLqrScales roll{5.0 * kDegToRad, 30.0 * kDegToRad, 5.0};   ///< body x (about the thrust axis)
  double tilt_max_rad = 25.0 * kDegToRad;        ///< desired-force cone half-angle about Up
  /// Bound on the velocity correction (k_r / k_v) e_r that a position error asks for, horizontal
  /// (norm) and vertical: a large error is closed at this speed instead of overshooting. In the
  /// linear region the law is exactly the LQR one.
  double horizontal_closing_speed_max_mps = 8.0;
  double vertical_closing_speed_max_mps = 4.0;
  bool drag_feedforward = true;                  ///< compensate predicted aero + ram drag
  bool aero_moment_feedforward = true;           ///< compensate the drag moment about the CoM (l_P)
  double air_density_kgpm3 = 1.225;              ///< for the drag prediction
  DisturbanceObserverParams disturbance_observer;
  TouchdownAttitudeParams touchdown_attitude;
  TouchdownGateParams touchdown_gate;
  double gravity_mps2 = 9.80665;                 ///< g acts along -Up
};

/// Reads the `control:` mapping (every key optional, defaults above); calls Finish() on it.
/// Throws ConfigError "file:line:col: key: reason". period_s is not read here (gnc_rate_hz).
[[nodiscard]] ControlParams ParseControlParams(ConfigNode& node);

/// Throws ConfigError (without location) if a parameter is out of range.
void ValidateControlParams(const ControlParams& params);

}  // namespace fsvf::control
