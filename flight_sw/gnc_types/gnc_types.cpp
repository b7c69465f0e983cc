#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::gnc {

NavState FromSensorFrame(const msg::SensorFrame& frame) {
  NavState s;
  s.t_ns = frame.t_ns;
  s.r_I_m = Vec3(frame.r_I_m[0], frame.r_I_m[1], frame.r_I_m[2]);
  s.v_I_mps = Vec3(frame.v_I_mps[0], frame.v_I_mps[1], frame.v_I_mps[2]);
  s.q_BI = Quat(frame.q_BI[0], frame.q_BI[1], frame.q_BI[2], frame.q_BI[3]);
  s.w_B_radps = Vec3(frame.w_B_radps[0], frame.w_B_radps[1], frame.w_B_radps[2]);
  s.mass_kg = frame.mass_kg;
  s.thrust_N = frame.thrust_N;
  return s;
}

EngineLimits LimitsFromSensorFrame(const msg::SensorFrame& frame) {
  return EngineLimits{frame.thrust_min_N, frame.thrust_max_N, frame.vane_max_rad};
}

}  // namespace fsvf::gnc
