#pragma once
// Static allocation: desired thrust magnitude and body torque -> engine thrust command and vane
// deflections. The vane geometry lives in ThrustDirection_B / VaneTorque_B (one formula, shared with
// the inverse below and checked against it by the tests).
//
// Thrust direction in B for vane pitch dp (jet rotated about y_B) and yaw dy (about z_B):
//   d_B = [cos dp cos dy, sin dy, -sin dp cos dy]
// The jet acts at -l_T x_B, so  tau_B = (-l_T x_B) x (T d_B) + [roll_gain T d_roll, 0, 0]
//   = [roll_gain T d_roll,  -l_T T sin dp cos dy,  -l_T T sin dy],
// with T the thrust produced: the engine's gross thrust less the vane drag loss (eq. 18, as in
// vehicle_sim) T = T_gross (1 - min(nu_D (dp^2 + dy^2) / d_design^2, nu_D)).
//
// Saturation (priority to attitude): the pitch/yaw torque is scaled down along its own direction until
// both deflections fit |d| <= vane_max; roll only gets the authority left on each vane,
// |d_roll| <= vane_max - max(|dp|, |dy|). The thrust command is clamped to [thrust_min, thrust_max].
#include "common/math/types.hpp"
#include "common/params/vehicle_params.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::control {

[[nodiscard]] Vec3 ThrustDirection_B(double vane_pitch_rad, double vane_yaw_rad);

/// Fraction of the gross thrust lost to the vanes' drag at these deflections (eq. 18).
[[nodiscard]] double VaneLossFraction(const VehicleParams& vehicle, double vane_pitch_rad,
                                      double vane_yaw_rad);

/// Torque about the CoM in B of the gross engine thrust deflected by the vanes (vane loss included).
[[nodiscard]] Vec3 VaneTorque_B(const VehicleParams& vehicle, double thrust_gross_N,
                                double vane_pitch_rad, double vane_yaw_rad, double vane_roll_rad);

struct AllocationOutput {
  double thrust_cmd_N = 0;          ///< gross engine thrust command
  double vane_pitch_rad = 0;
  double vane_yaw_rad = 0;
  double vane_roll_rad = 0;
  Vec3 torque_B_Nm = Vec3::Zero();  ///< torque the deflections produce at thrust_effective_N
  bool vanes_limited = false;
  bool thrust_limited = false;
};

/// thrust_des_N: desired force along the thrust line (produced, after the vane loss);
/// torque_des_B_Nm: desired torque; thrust_effective_N: gross engine thrust the vanes act on now
/// (measured: the spool lag), used to turn torques into deflections (<= 0: thrust_des_N).
/// Pure, no allocation; the vane loss is solved by a fixed number of fixed-point steps.
[[nodiscard]] AllocationOutput Allocate(const VehicleParams& vehicle, double thrust_des_N,
                                        const Vec3& torque_des_B_Nm, double thrust_effective_N,
                                        const gnc::EngineLimits& limits);

}  // namespace fsvf::control
