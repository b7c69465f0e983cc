#pragma once
// Data types of the control chain (position LQR -> desired force -> attitude LQR -> allocation).
// Frames: I = Up-East-North (origin at the takeoff pad), B = body (x along the thrust axis, to the nose).
#include "common/math/types.hpp"
#include "common/msg/messages.hpp"
#include "common/time/time.hpp"

namespace fsvf::control {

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

struct ControlOutput {
  double thrust_cmd_N = 0;
  double vane_pitch_rad = 0;
  double vane_yaw_rad = 0;
  double vane_roll_rad = 0;
  Vec3 force_des_I_N = Vec3::Zero();   ///< after tilt cone and thrust clamps
  Vec3 torque_des_B_Nm = Vec3::Zero(); ///< attitude controller output (before vane saturation)
  double tilt_cmd_rad = 0;             ///< angle of force_des_I_N from Up
  bool saturated = false;              ///< any of the flags below
  bool tilt_limited = false;           ///< desired force cut back to the tilt cone
  bool thrust_limited = false;         ///< thrust magnitude clamped to [min, max]
  bool vanes_limited = false;          ///< vane deflection limit reached (torque not fully produced)
  bool invalid_input = false;          ///< non-finite reference/state/limits: safe command (hover
                                       ///< thrust of the design mass, vanes centred) was output
  Vec3 drag_pred_I_N = Vec3::Zero();   ///< predicted aero + ram drag compensated in force_des_I_N
};

}  // namespace fsvf::control
