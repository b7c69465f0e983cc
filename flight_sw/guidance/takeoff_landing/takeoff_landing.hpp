#pragma once
// Reference generators of the takeoff (mode 1) and landing (mode 3) guidance. Pure functions of the
// navigation state: the vertical axis is a velocity reference (the position reference follows the
// vehicle, so there is no vertical position error), the lateral axes hold the pad (or, when the pad is
// out of reach, only null the lateral velocity).
#include "common/math/types.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::guidance {

struct TakeoffParams {
  double climb_rate_mps = 3.0;   ///< vertical speed reference
  double end_altitude_m = 4.5;   ///< the MVM hands over to optimal guidance here; held if reached
};

struct LandingParams {
  double descent_rate_mps = 0.5; ///< touchdown vertical speed
  double start_altitude_m = 4.0; ///< the MVM switches to landing guidance below this height
};

/// Climb at climb_rate over the pad (East/North of pad_I_m), zero lateral velocity. At or above
/// end_altitude the reference holds end_altitude (zero vertical speed) until the mode changes.
[[nodiscard]] gnc::PositionReference TakeoffReference(const TakeoffParams& params,
                                                          const Vec3& pad_I_m,
                                                          const gnc::NavState& nav);

/// Descend at descent_rate. pad_reachable: hold the pad's East/North; otherwise only null the
/// lateral velocity (the lateral position reference follows the vehicle).
[[nodiscard]] gnc::PositionReference LandingReference(const LandingParams& params,
                                                          const Vec3& pad_I_m,
                                                          const gnc::NavState& nav,
                                                          bool pad_reachable);

}  // namespace fsvf::guidance
