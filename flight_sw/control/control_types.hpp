#pragma once
// Output of the control chain (position LQR -> desired force -> attitude LQR -> allocation).
// Frames: I = Up-East-North (origin at the takeoff pad), B = body (x along the thrust axis, to the nose).
// The navigation state, position reference and engine limits it reads are in flight_sw/gnc_types/.
#include "common/math/types.hpp"

namespace fsvf::control {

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
  bool touchdown_tilt_limited = false; ///< body tilt capped for touchdown (also sets tilt_limited)
  bool touchdown_gate_holding = false; ///< the touchdown gate stopped the descent (vehicle pushed)
  bool invalid_input = false;          ///< non-finite reference/state/limits: safe command (hover
                                       ///< thrust of the design mass, vanes centred) was output
  Vec3 drag_pred_I_N = Vec3::Zero();   ///< predicted aero + ram drag compensated in force_des_I_N
  Vec3 disturbance_est_I_mps2 = Vec3::Zero();  ///< observer's estimate cancelled in force_des_I_N
  bool disturbance_est_active = false;  ///< the observer was estimating (airborne, enabled)
};

}  // namespace fsvf::control
