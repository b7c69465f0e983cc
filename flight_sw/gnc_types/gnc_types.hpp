#pragma once
// Types shared by guidance, the mode manager and control: the navigation state, the position
// reference handed from guidance to control, and the available engine ranges. A leaf library (only
// common/), so that guidance and the MVM do not depend on the controller.
// Frames: I = Up-East-North (origin at the takeoff pad), B = body (x along the thrust axis).
#include "common/math/types.hpp"
#include "common/msg/messages.hpp"
#include "common/time/time.hpp"

namespace fsvf::gnc {

/// Navigation state used by guidance and control (from the sensor frame).
struct NavState {
  TimeNs t_ns = 0;
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  Quat q_BI = Quat(1.0, 0.0, 0.0, 0.0);
  Vec3 w_B_radps = Vec3::Zero();
  double mass_kg = 0;   ///< <= 0: unknown, the controller uses the design model's wet mass
  double thrust_N = 0;  ///< measured engine thrust (vane gain scheduling); <= 0: use the command
};

[[nodiscard]] NavState FromSensorFrame(const msg::SensorFrame& frame);

/// Position reference at the current time.
struct PositionReference {
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  Vec3 a_I_mps2 = Vec3::Zero();  ///< feed-forward acceleration (non-gravitational part: T/m + g of a plan)
};

/// Currently available actuator ranges (from the engine status of the sensor frame).
struct EngineLimits {
  double thrust_min_N = 0;
  double thrust_max_N = 0;
  double vane_max_rad = 0;  ///< symmetric limit of each vane pair
};

[[nodiscard]] EngineLimits LimitsFromSensorFrame(const msg::SensorFrame& frame);

}  // namespace fsvf::gnc
