#pragma once
// Touchdown gate (docs/control.md, issue 13): below a height above the landing pad the vehicle does
// not touch down while it is being pushed. If it is not upright and steady (body tilt, angular rate,
// horizontal position error or horizontal speed above a "close" threshold) the descent stops (the
// vertical speed reference is zero, or a slow climb below a floor height) until every one of those
// is below its lower "open" threshold for recover_s; then the descent resumes. A bound on the total
// hold time of one landing (fuel) ends the gating: after it the vehicle lands anyway.
// Pure: explicit parameters, input and state; no clock (the period comes in), no allocation.
#include <cstdint>
#include <optional>

#include "flight_sw/control/control_params.hpp"

namespace fsvf::control {

/// What the gate looks at, in one G&C period.
struct TouchdownGateInput {
  std::optional<double> height_above_pad_m;  ///< null: not landing (the gate resets)
  double tilt_rad = 0.0;                     ///< body x axis from Up (measured attitude)
  double rate_radps = 0.0;                   ///< |omega_B| (measured)
  double offset_m = 0.0;                     ///< horizontal position error to the reference
  double speed_mps = 0.0;                    ///< horizontal speed error to the reference (measured)
  double ref_speed_mps = 0.0;                ///< horizontal speed of the reference (a divert's taxi)
};

struct TouchdownGateState {
  bool holding = false;        ///< the descent is stopped
  bool exhausted = false;      ///< hold_max_s used up: no more holds in this landing
  double steady_s = 0.0;       ///< time in a row with every quantity below its open threshold
  double held_total_s = 0.0;   ///< total hold time of this landing
  std::uint32_t holds = 0;     ///< holds started in this landing
};

/// True when any quantity is above its close threshold (a non-finite one counts as above).
[[nodiscard]] bool TouchdownGateDisturbed(const TouchdownGateParams& params,
                                          const TouchdownGateInput& in);
/// True when every quantity is below its open threshold.
[[nodiscard]] bool TouchdownGateSteady(const TouchdownGateParams& params,
                                       const TouchdownGateInput& in);

/// One period of dt_s. Not landing or disabled: the initial state. A hold starts between
/// commit_height_m and height_m when TouchdownGateDisturbed and the reference is not moving
/// sideways (ref_speed_mps below speed_open_mps: a divert's taxi is no touchdown), and goes on at any height (a hover
/// drifts across height_m) until it ends; a non-finite height ends it (the account is kept). Holding: held_total_s grows by dt_s; the hold ends
/// after recover_s steady or when held_total_s reaches hold_max_s (then exhausted).
[[nodiscard]] TouchdownGateState UpdateTouchdownGate(const TouchdownGateParams& params,
                                                     const TouchdownGateState& state,
                                                     const TouchdownGateInput& in, double dt_s);

/// The vertical speed reference while holding at a height above the pad: climb_rate_mps below
/// climb_below_m, else 0.
[[nodiscard]] double TouchdownGateHoldVerticalSpeed(const TouchdownGateParams& params,
                                                    double height_above_pad_m);

}  // namespace fsvf::control
