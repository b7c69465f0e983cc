#include "flight_sw/control/allocation.hpp"

#include <algorithm>
#include <cmath>

namespace fsvf::control {

Vec3 ThrustDirection_B(double dp, double dy) {
  return Vec3(std::cos(dp) * std::cos(dy), std::sin(dy), -std::sin(dp) * std::cos(dy));
}

double VaneLossFraction(const VehicleParams& vehicle, double dp, double dy) {
  const double dmax = vehicle.vanes.deflection_max_rad;
  if (!(dmax > 0.0)) return 0.0;
  return std::min(vehicle.engine.nu_D * (dp * dp + dy * dy) / (dmax * dmax), vehicle.engine.nu_D);
}

Vec3 VaneTorque_B(const VehicleParams& vehicle, double thrust_gross_N, double dp, double dy,
                  double dr) {
  const double thrust_N = thrust_gross_N * (1.0 - VaneLossFraction(vehicle, dp, dy));
  const Vec3 arm_B(-vehicle.engine.lever_thrust_m, 0.0, 0.0);
  Vec3 tau = arm_B.cross(thrust_N * ThrustDirection_B(dp, dy));
  tau.x() += vehicle.vanes.roll_gain_m * thrust_N * dr;
  return tau;
}

AllocationOutput Allocate(const VehicleParams& vehicle, double thrust_des_N,
                          const Vec3& torque_des_B_Nm, double thrust_effective_N,
                          const gnc::EngineLimits& limits) {
  AllocationOutput out;
  const double t_lo = std::max(limits.thrust_min_N, 0.0);
  const double t_hi = std::max(limits.thrust_max_N, t_lo);
  const double vane_max = std::clamp(limits.vane_max_rad, 0.0, 0.5 * kPi - 1e-3);

  // Vane effectiveness scales with the thrust the jet has now; never below idle (no division by 0).
  double t_eff = thrust_effective_N > 0.0 ? thrust_effective_N : thrust_des_N;
  t_eff = std::max(t_eff, std::max(t_lo, 1.0));

  // Inverse of VaneTorque_B: s_z = sin dy, s_y = sin dp cos dy at the produced thrust, which
  // depends on the deflections through the vane loss (a contraction: a few steps suffice).
  const double l_T = vehicle.engine.lever_thrust_m;
  const double s_max = std::sin(vane_max);
  double dp = 0.0, dy = 0.0, t_prod = t_eff;
  double lambda = 1.0;
  for (int it = 0; it < 10; ++it) {
    t_prod = t_eff * (1.0 - VaneLossFraction(vehicle, dp, dy));
    const double s_y = -torque_des_B_Nm.y() / (l_T * t_prod);
    const double s_z = -torque_des_B_Nm.z() / (l_T * t_prod);
    // Largest scale lambda <= 1 with |lambda s_z| <= s_max and
    // |lambda s_y| / sqrt(1 - lambda^2 s_z^2) <= s_max <=> lambda^2 (s_y^2 + s_max^2 s_z^2) <= s_max^2.
    lambda = 1.0;
    const double den = std::sqrt(s_y * s_y + s_max * s_max * s_z * s_z);
    if (den > s_max) lambda = s_max / den;
    if (std::abs(s_z) * lambda > s_max) lambda = s_max / std::abs(s_z);
    dy = std::asin(std::clamp(lambda * s_z, -s_max, s_max));
    dp = std::asin(std::clamp(lambda * s_y / std::cos(dy), -s_max, s_max));
  }
  t_prod = t_eff * (1.0 - VaneLossFraction(vehicle, dp, dy));
  out.vanes_limited = lambda < 1.0;

  const double roll_gain = vehicle.vanes.roll_gain_m;
  double dr = roll_gain > 0.0 ? torque_des_B_Nm.x() / (roll_gain * t_prod) : 0.0;
  const double roll_room = std::max(0.0, vane_max - std::max(std::abs(dp), std::abs(dy)));
  if (std::abs(dr) > roll_room) {
    dr = std::clamp(dr, -roll_room, roll_room);
    out.vanes_limited = true;
  }

  // The vanes turn part of the jet sideways and cost the vane loss: raise the gross command to keep
  // the axial component of the produced thrust.
  const double axial = ThrustDirection_B(dp, dy).x() * (1.0 - VaneLossFraction(vehicle, dp, dy));
  const double t_cmd = thrust_des_N / axial;
  out.thrust_cmd_N = std::clamp(t_cmd, t_lo, t_hi);
  out.thrust_limited = t_cmd < t_lo || t_cmd > t_hi;
  out.vane_pitch_rad = dp;
  out.vane_yaw_rad = dy;
  out.vane_roll_rad = dr;
  out.torque_B_Nm = VaneTorque_B(vehicle, t_eff, dp, dy, dr);
  return out;
}

}  // namespace fsvf::control
