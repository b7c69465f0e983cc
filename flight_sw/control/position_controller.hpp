#pragma once
// Position controller: per-axis LQR on the translational double integrator (input = acceleration,
// gains from the discrete Riccati equation at the G&C period), with feed-forward of the reference
// acceleration and of the predicted drag:
//   f_des_I = m (a_ref + K_r (r_ref - r) + K_v (v_ref - v) - d_est_I - g_I) - D_pred_I
// (d_est_I: the disturbance observer's estimate of the unmodelled acceleration, disturbance_observer.hpp)
// written as K_v (sat((K_r / K_v) (r_ref - r)) + v_ref - v): the position error's velocity correction
// is bounded by the closing-speed limits (identical to the LQR law below them).
// then limited: vertical component kept >= thrust_min cos(tilt_max), horizontal part cut back to the
// tilt cone |f_h| <= tan(tilt_max) f_up, magnitude clamped to [thrust_min, thrust_max] (vertical first).
#include <Eigen/Dense>

#include "common/math/types.hpp"
#include "common/params/vehicle_params.hpp"
#include "flight_sw/control/control_params.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::control {

struct PositionOutput {
  Vec3 force_des_I_N = Vec3::Zero();
  Vec3 drag_pred_I_N = Vec3::Zero();
  Vec3 accel_cmd_I_mps2 = Vec3::Zero();  ///< a_ref + feedback (before limits)
  bool tilt_limited = false;
  bool thrust_limited = false;
};

class PositionController {
 public:
  /// Computes the gains; throws ConfigError / std::invalid_argument on bad parameters.
  PositionController(const VehicleParams& design_model, const ControlParams& params);

  [[nodiscard]] PositionOutput Step(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                    const gnc::EngineLimits& limits, const Vec3& wind_est_I_mps,
                                    const Vec3& disturbance_est_I_mps2 = Vec3::Zero()) const;

  /// Gains [k_r 1/s^2, k_v 1/s] of the horizontal (East, North) and vertical (Up) axes.
  [[nodiscard]] const Eigen::RowVector2d& GainHorizontal() const { return k_horizontal_; }
  [[nodiscard]] const Eigen::RowVector2d& GainVertical() const { return k_vertical_; }
  [[nodiscard]] double Mass(const gnc::NavState& nav) const;

 private:
  VehicleParams vehicle_;
  ControlParams params_;
  Eigen::RowVector2d k_horizontal_;
  Eigen::RowVector2d k_vertical_;
};

/// Applies the tilt cone and the thrust range to a desired force (vertical component first).
/// Returns the limited force; sets the flags.
[[nodiscard]] Vec3 LimitForce(const Vec3& force_I_N, double tilt_max_rad, double thrust_min_N,
                              double thrust_max_N, bool* tilt_limited, bool* thrust_limited);

}  // namespace fsvf::control
