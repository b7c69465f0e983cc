#include "common/math/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace fsvf {

Quat QuatIdentity() { return Quat(1.0, 0.0, 0.0, 0.0); }

Quat QuatFromAxisAngle(const Vec3& axis, double angle_rad) {
  const Vec3 u = axis.normalized();
  const double s = std::sin(0.5 * angle_rad);
  return Quat(std::cos(0.5 * angle_rad), s * u.x(), s * u.y(), s * u.z());
}

Quat QuatMultiply(const Quat& p, const Quat& q) {
  const double p0 = p[0];
  const Vec3 pv = p.tail<3>();
  const double q0 = q[0];
  const Vec3 qv = q.tail<3>();
  Quat r;
  r[0] = p0 * q0 - pv.dot(qv);
  r.tail<3>() = p0 * qv + q0 * pv + pv.cross(qv);
  return r;
}

Quat QuatConjugate(const Quat& q) { return Quat(q[0], -q[1], -q[2], -q[3]); }

Quat QuatNormalized(const Quat& q) { return q / q.norm(); }

Mat3 DcmBodyToInertial(const Quat& q) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  Mat3 r;
  r << q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2.0 * (q1 * q2 - q0 * q3), 2.0 * (q1 * q3 + q0 * q2),
      2.0 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2.0 * (q2 * q3 - q0 * q1),
      2.0 * (q1 * q3 - q0 * q2), 2.0 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
  return r;
}

Quat QuatFromDcm(const Mat3& m) {
  // Shepperd: pick the largest of the four squared components for numerical safety.
  const double tr = m.trace();
  Quat q;
  const double c[4] = {tr, m(0, 0), m(1, 1), m(2, 2)};
  const int i = static_cast<int>(std::max_element(c, c + 4) - c);
  if (i == 0) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    q << 0.25 * s, (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s;
  } else if (i == 1) {
    const double s = 2.0 * std::sqrt(1.0 + m(0, 0) - m(1, 1) - m(2, 2));
    q << (m(2, 1) - m(1, 2)) / s, 0.25 * s, (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s;
  } else if (i == 2) {
    const double s = 2.0 * std::sqrt(1.0 + m(1, 1) - m(0, 0) - m(2, 2));
    q << (m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, 0.25 * s, (m(1, 2) + m(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m(2, 2) - m(0, 0) - m(1, 1));
    q << (m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, 0.25 * s;
  }
  if (q[0] < 0.0) q = -q;
  return q.normalized();
}

Mat3 Skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

Mat4 OmegaMatrix(const Vec3& w) {
  Mat4 o;
  o << 0.0, -w.x(), -w.y(), -w.z(),  //
      w.x(), 0.0, w.z(), -w.y(),      //
      w.y(), -w.z(), 0.0, w.x(),      //
      w.z(), w.y(), -w.x(), 0.0;
  return o;
}

Quat QuatDerivative(const Quat& q_BI, const Vec3& w_B) { return 0.5 * OmegaMatrix(w_B) * q_BI; }

double TiltAngle(const Quat& q_BI) {
  // Up component of the body x axis: first column, first row of R_IB.
  const double q0 = q_BI[0], q1 = q_BI[1], q2 = q_BI[2], q3 = q_BI[3];
  const double n2 = q_BI.squaredNorm();
  const double c = (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) / n2;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace fsvf
