#pragma once
// Fixed-size Eigen types used across the project (no heap allocation).
#include <Eigen/Dense>

namespace fsvf {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

/// Quaternion, scalar first: q = [q0, q1, q2, q3] = [cos(a/2), sin(a/2) * axis].
using Quat = Eigen::Vector4d;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace fsvf
