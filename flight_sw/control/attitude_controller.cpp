#include "flight_sw/control/attitude_controller.hpp"

#include <cmath>

#include "common/math/rotation.hpp"
#include "flight_sw/control/lqr.hpp"

namespace fsvf::control {

Quat ThrustAxisAttitude(const Vec3& dir_I) {
  const double n = dir_I.norm();
  if (!(n > 0.0)) return QuatIdentity();
  const Vec3 d = dir_I / n;
  // Half-angle form of the shortest rotation from e_up to d (stable down to zero tilt).
  const Vec3 e_up(1.0, 0.0, 0.0);
  const double c = 1.0 + e_up.dot(d);
  if (c < 1e-9) return Quat(0.0, 0.0, 1.0, 0.0);  // upside down: any half turn about a horizontal axis
  const Vec3 axis = e_up.cross(d);
  Quat q(c, axis.x(), axis.y(), axis.z());
  return q.normalized();
}

Vec3 AttitudeError_B(const Quat& q_BI, const Quat& q_target_BI) {
  Quat qe = QuatMultiply(QuatConjugate(q_BI), q_target_BI);
  if (qe[0] < 0.0) qe = -qe;  // shortest way round
  const Vec3 v = qe.tail<3>();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(s, qe[0]) / s) * v;
}

AttitudeController::AttitudeController(const VehicleParams& design_model,
                                       const ControlParams& params)
    : inertia_kgm2_(design_model.mass.inertia_diag_kgm2) {
  ValidateControlParams(params);
  if (!(inertia_kgm2_.minCoeff() > 0.0)) throw ConfigError("control: design model inertia <= 0");
  for (int i = 0; i < 3; ++i) {
    const AttitudeLqrScales& s = i == 0 ? params.roll : params.tilt;
    gains_.row(i) = DoubleIntegratorLqrGain(params.period_s, 1.0 / inertia_kgm2_(i),
                                            s.angle_scale_rad, s.rate_scale_radps,
                                            s.torque_scale_Nm);
  }
}

Vec3 AttitudeController::Step(const Quat& q_target_BI, const gnc::NavState& nav,
                              const Vec3& moment_ff_B_Nm) const {
  const Vec3 theta_B = AttitudeError_B(nav.q_BI, q_target_BI);
  const Vec3& w = nav.w_B_radps;
  Vec3 tau = gains_.col(0).cwiseProduct(theta_B) - gains_.col(1).cwiseProduct(w);
  // Cancel the gyroscopic coupling so each axis is the double integrator the gains were made for.
  tau += w.cross(inertia_kgm2_.cwiseProduct(w));
  tau -= moment_ff_B_Nm;
  return tau;
}

}  // namespace fsvf::control
