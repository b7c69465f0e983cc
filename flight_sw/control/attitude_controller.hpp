#pragma once
// Attitude controller: per-body-axis LQR on the rotational double integrator I_i w_i' = tau_i (gains
// from the discrete Riccati equation with the design model's inertia), tracking the thrust-direction
// target x_B -> f_des / |f_des| with the rotation about the thrust axis (roll/heading) held at zero:
// the target attitude is the shortest rotation from Up to the desired force direction.
//   tau_B = K_angle theta_err_B - K_rate w_B + w_B x (J w_B) - M_aero_pred_B
#include <Eigen/Dense>

#include "common/math/types.hpp"
#include "common/params/vehicle_params.hpp"
#include "flight_sw/control/control_params.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::control {

/// Target attitude whose x axis is along dir_I (shortest rotation from Up; zero twist).
[[nodiscard]] Quat ThrustAxisAttitude(const Vec3& dir_I);

/// Rotation vector [rad] in B taking the body frame to the target (angle-axis of q_BI* x q_target).
[[nodiscard]] Vec3 AttitudeError_B(const Quat& q_BI, const Quat& q_target_BI);

class AttitudeController {
 public:
  AttitudeController(const VehicleParams& design_model, const ControlParams& params);

  /// q_target_BI: target attitude (e.g. ThrustAxisAttitude of the desired force);
  /// moment_ff_B_Nm: predicted external moment to cancel (e.g. aero drag about the CoM).
  [[nodiscard]] Vec3 Step(const Quat& q_target_BI, const gnc::NavState& nav,
                          const Vec3& moment_ff_B_Nm) const;

  /// Row i = [k_angle N m/rad, k_rate N m s/rad] of body axis i (x roll, y pitch, z yaw).
  [[nodiscard]] const Eigen::Matrix<double, 3, 2>& Gains() const { return gains_; }

 private:
  Vec3 inertia_kgm2_;
  Eigen::Matrix<double, 3, 2> gains_;
};

}  // namespace fsvf::control
