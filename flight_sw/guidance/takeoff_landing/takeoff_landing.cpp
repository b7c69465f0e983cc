#include "flight_sw/guidance/takeoff_landing/takeoff_landing.hpp"

namespace fsvf::guidance {

gnc::PositionReference TakeoffReference(const TakeoffParams& params, const Vec3& pad_I_m,
                                            const gnc::NavState& nav) {
  gnc::PositionReference ref;
  ref.r_I_m = Vec3(nav.r_I_m.x(), pad_I_m.y(), pad_I_m.z());
  ref.v_I_mps = Vec3(params.climb_rate_mps, 0.0, 0.0);
  ref.a_I_mps2 = Vec3::Zero();
  const double end_up_m = pad_I_m.x() + params.end_altitude_m;
  if (nav.r_I_m.x() >= end_up_m) {
    ref.r_I_m.x() = end_up_m;
    ref.v_I_mps.x() = 0.0;
  }
  return ref;
}

gnc::PositionReference LandingReference(const LandingParams& params, const Vec3& pad_I_m,
                                            const gnc::NavState& nav, bool pad_reachable) {
  gnc::PositionReference ref;
  ref.v_I_mps = Vec3(-params.descent_rate_mps, 0.0, 0.0);
  ref.a_I_mps2 = Vec3::Zero();
  if (pad_reachable) {
    ref.r_I_m = Vec3(nav.r_I_m.x(), pad_I_m.y(), pad_I_m.z());
  } else {
    ref.r_I_m = nav.r_I_m;
  }
  return ref;
}

}  // namespace fsvf::guidance
