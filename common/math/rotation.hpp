#pragma once
// Attitude kinematics, reference eq. (3)-(6). See common/math/NOTATION.md.
//
// q_BI is the scalar-first unit quaternion of the body frame B relative to the inertial frame I
// (Up-East-North). R_IB(q_BI) maps body components to inertial components: v_I = R_IB * v_B.
// The identity quaternion means body x (thrust axis) along Up: the vehicle standing on its pad.
#include "common/math/types.hpp"

namespace fsvf {

[[nodiscard]] Quat QuatIdentity();
/// Rotation of angle_rad about unit axis (components in the parent frame).
[[nodiscard]] Quat QuatFromAxisAngle(const Vec3& axis, double angle_rad);
/// Hamilton product p ⊗ q (scalar first).
[[nodiscard]] Quat QuatMultiply(const Quat& p, const Quat& q);
[[nodiscard]] Quat QuatConjugate(const Quat& q);
[[nodiscard]] Quat QuatNormalized(const Quat& q);

/// Direction cosine matrix, reference eq. (4): body -> inertial, v_I = R_IB(q) v_B.
[[nodiscard]] Mat3 DcmBodyToInertial(const Quat& q_BI);
/// Quaternion from a proper rotation matrix (Shepperd's method, scalar kept non-negative).
[[nodiscard]] Quat QuatFromDcm(const Mat3& R_IB);

/// Cross-product (skew) matrix, eq. (6): Skew(a) * b = a x b.
[[nodiscard]] Mat3 Skew(const Vec3& a);
/// Quaternion-rate matrix, eq. (6): q_dot = 0.5 * Omega(w_B) * q for body rates w_B.
[[nodiscard]] Mat4 OmegaMatrix(const Vec3& w_B);
/// Kinematics, eq. (6a): q_dot = 0.5 * Omega(w_B) q.
[[nodiscard]] Quat QuatDerivative(const Quat& q_BI, const Vec3& w_B);

/// Angle between body x (thrust axis) and inertial Up [rad], in [0, pi].
[[nodiscard]] double TiltAngle(const Quat& q_BI);

}  // namespace fsvf
