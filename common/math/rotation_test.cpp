#include "common/math/rotation.hpp"

#include <random>

#include <catch2/catch.hpp>

using namespace fsvf;

namespace {
Quat RandomQuat(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
}
}  // namespace

TEST_CASE("DCM of a unit quaternion is a proper rotation", "[common][math]") {
  std::mt19937 rng(42);
  for (int i = 0; i < 100; ++i) {
    const Mat3 r = DcmBodyToInertial(RandomQuat(rng));
    CHECK((r * r.transpose() - Mat3::Identity()).norm() < 1e-14);
    CHECK(r.determinant() == Approx(1.0).margin(1e-14));
  }
}

TEST_CASE("DCM matches the axis-angle rotation (Rodrigues) and composes like the product", "[common][math]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
    const double angle = 2.0 * n(rng);
    // Independent reference: Eigen's AngleAxis.
    const Mat3 ref = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    CHECK((DcmBodyToInertial(QuatFromAxisAngle(axis, angle)) - ref).norm() < 1e-13);
    const Quat p = RandomQuat(rng), q = RandomQuat(rng);
    CHECK((DcmBodyToInertial(QuatMultiply(p, q)) - DcmBodyToInertial(p) * DcmBodyToInertial(q)).norm() < 1e-13);
    CHECK((DcmBodyToInertial(QuatConjugate(p)) - DcmBodyToInertial(p).transpose()).norm() < 1e-13);
    const Quat back = QuatFromDcm(DcmBodyToInertial(p));
    CHECK(std::min((back - p).norm(), (back + p).norm()) < 1e-12);
  }
}

TEST_CASE("Skew matrix is the cross product and Omega(w) q equals q (x) [0, w]", "[common][math]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Vec3 a(n(rng), n(rng), n(rng)), b(n(rng), n(rng), n(rng));
    CHECK((Skew(a) * b - a.cross(b)).norm() < 1e-14);
    CHECK((Skew(a) + Skew(a).transpose()).norm() == 0.0);
    const Quat q = RandomQuat(rng);
    const Quat wq(0.0, a.x(), a.y(), a.z());
    CHECK((OmegaMatrix(a) * q - QuatMultiply(q, wq)).norm() < 1e-14);
  }
}

TEST_CASE("Constant body rate integrates to the axis-angle rotation", "[common][math]") {
  // q(t) = q0 (x) exp(w t / 2): integrate q_dot with small RK4 steps and compare.
  const Vec3 w(0.3, -0.2, 0.5);
  Quat q = QuatIdentity();
  const double dt = 1e-3;
  for (int i = 0; i < 2000; ++i) {
    const Quat k1 = QuatDerivative(q, w);
    const Quat k2 = QuatDerivative(q + 0.5 * dt * k1, w);
    const Quat k3 = QuatDerivative(q + 0.5 * dt * k2, w);
    const Quat k4 = QuatDerivative(q + dt * k3, w);
    q += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Quat ref = QuatFromAxisAngle(w.normalized(), w.norm() * 2.0);
  CHECK((q - ref).norm() < 1e-10);
}

TEST_CASE("Tilt angle is the angle of body x from Up", "[common][math]") {
  CHECK(TiltAngle(QuatIdentity()) == 0.0);
  CHECK(TiltAngle(QuatFromAxisAngle(Vec3::UnitY(), 0.3)) == Approx(0.3));
  CHECK(TiltAngle(QuatFromAxisAngle(Vec3::UnitX(), 1.0)) == Approx(0.0).margin(1e-12));  // roll
  CHECK(TiltAngle(QuatFromAxisAngle(Vec3(0, 1, 1), 0.7)) == Approx(0.7));
}
