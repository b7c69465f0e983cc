#include "flight_sw/control/lqr.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>

using fsvf::control::DareResidual;
using fsvf::control::DoubleIntegratorLqrGain;
using fsvf::control::SolveDare;

namespace {
Eigen::MatrixXd M1(double x) { return Eigen::MatrixXd::Constant(1, 1, x); }
}  // namespace

TEST_CASE("scalar DARE matches the closed-form root of its quadratic", "[control][lqr]") {
  // p = q + a^2 p - a^2 b^2 p^2 / (r + b^2 p)  <=>  b^2 p^2 + (r (1 - a^2) - q b^2) p - q r = 0.
  for (const double a : {0.5, 1.0, 1.2, -2.0}) {
    for (const double b : {0.1, 1.0, 3.0}) {
      const double q = 2.0, r = 0.7;
      const double c1 = r * (1.0 - a * a) - q * b * b;
      const double p = (-c1 + std::sqrt(c1 * c1 + 4.0 * b * b * q * r)) / (2.0 * b * b);
      const auto res = SolveDare(M1(a), M1(b), M1(q), M1(r));
      CHECK(res.X(0, 0) == Approx(p).epsilon(1e-12));
      CHECK(res.K(0, 0) == Approx(a * b * p / (r + b * b * p)).epsilon(1e-12));
      CHECK(std::abs(a - b * res.K(0, 0)) < 1.0);
    }
  }
}

TEST_CASE("DARE of the discrete double integrator reproduces the hand-derived textbook solution",
          "[control][lqr]") {
  // A = [1 1; 0 1], B = [0; 1], Q = I, R = 1 (the classic dlqr/dare example). With X = [a b; b c]
  // the DARE reduces to b^2 = 1 + c, a = (b + c)/b and b^4 - b^3 - 3 b^2 - b + 1 = 0, a palindromic
  // quartic: s = b + 1/b solves s^2 - s - 5 = 0. To 4 digits X = [2.9471 2.3692; 2.3692 4.6131],
  // K = [0.4221 1.2439] (what dare/dlqr print for this example).
  const double s = 0.5 * (1.0 + std::sqrt(21.0));
  const double b = 0.5 * (s + std::sqrt(s * s - 4.0));
  const double c = b * b - 1.0;
  const double a = (b + c) / b;
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1, 1, 0, 1;
  B << 0, 1;
  const auto res = SolveDare(A, B, Eigen::MatrixXd::Identity(2, 2), M1(1.0));
  CHECK(res.X(0, 0) == Approx(a).epsilon(1e-12));
  CHECK(res.X(0, 1) == Approx(b).epsilon(1e-12));
  CHECK(res.X(1, 0) == Approx(b).epsilon(1e-12));
  CHECK(res.X(1, 1) == Approx(c).epsilon(1e-12));
  CHECK(res.X(0, 0) == Approx(2.9471).margin(1e-4));
  CHECK(res.X(1, 1) == Approx(4.6131).margin(1e-4));
  CHECK(res.K(0, 0) == Approx(b / (1.0 + c)).epsilon(1e-12));
  CHECK(res.K(0, 1) == Approx((b + c) / (1.0 + c)).epsilon(1e-12));
  CHECK(res.K(0, 0) == Approx(0.4221).margin(1e-4));
  CHECK(res.K(0, 1) == Approx(1.2439).margin(1e-4));
}

TEST_CASE("DARE on random stabilisable systems: small residual, stable closed loop, PSD solution",
          "[control][lqr]") {
  std::mt19937 rng(12345);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 5;
    const int m = 1 + trial % 3;
    Eigen::MatrixXd A(n, n), B(n, m), Cq(n, n), Cr(m, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = 0.6 * nd(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) B(i, j) = nd(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) Cq(i, j) = nd(rng);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) Cr(i, j) = nd(rng);
    const Eigen::MatrixXd Q = Cq.transpose() * Cq;
    const Eigen::MatrixXd R = Cr.transpose() * Cr + 0.1 * Eigen::MatrixXd::Identity(m, m);
    const auto res = SolveDare(A, B, Q, R);
    const Eigen::MatrixXd resid = DareResidual(A, B, Q, R, res.X);
    CHECK(resid.cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, res.X.cwiseAbs().maxCoeff()));
    const Eigen::MatrixXd Acl = A - B * res.K;
    const Eigen::EigenSolver<Eigen::MatrixXd> es(Acl, false);
    double rho = 0.0;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) rho = std::max(rho, std::abs(es.eigenvalues()(i)));
    CHECK(rho < 1.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ex(res.X);
    CHECK(ex.eigenvalues().minCoeff() >= -1e-9);
    CHECK(res.iterations < 60);
  }
}

TEST_CASE("LQR cost of the stabilising gain matches x0' X x0 from a long simulation",
          "[control][lqr]") {
  // Independent check of optimality: the infinite-horizon cost sum (x'Qx + u'Ru) along the closed
  // loop equals x0' X x0, and perturbing the gain only increases it.
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1.0, 0.1, 0.0, 1.0;
  B << 0.005, 0.1;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = M1(0.5);
  const auto res = SolveDare(A, B, Q, R);
  auto cost = [&](const Eigen::MatrixXd& K) {
    Eigen::VectorXd x(2);
    x << 1.0, -0.5;
    double j = 0;
    for (int k = 0; k < 20000; ++k) {
      const Eigen::VectorXd u = -K * x;
      j += x.dot(Q * x) + u.dot(R * u);
      x = A * x + B * u;
    }
    return j;
  };
  Eigen::VectorXd x0(2);
  x0 << 1.0, -0.5;
  CHECK(cost(res.K) == Approx(x0.dot(res.X * x0)).epsilon(1e-9));
  Eigen::MatrixXd Kp = res.K;
  Kp(0, 0) *= 1.05;
  CHECK(cost(Kp) > cost(res.K));
  Kp = res.K;
  Kp(0, 1) *= 0.95;
  CHECK(cost(Kp) > cost(res.K));
}

TEST_CASE("double-integrator LQR gain tends to the continuous-time closed form as dt -> 0",
          "[control][lqr]") {
  // Continuous LQR of p'' = u with Q = diag(q1, q2), R = r: k_p = sqrt(q1/r),
  // k_v = sqrt(q2/r + 2 sqrt(q1/r)). Bryson scales (1 m, 1 m/s, 1 m/s^2): K = [1, sqrt(3)].
  const Eigen::RowVector2d k = DoubleIntegratorLqrGain(1e-4, 1.0, 1.0, 1.0, 1.0);
  CHECK(k(0) == Approx(1.0).epsilon(1e-3));
  CHECK(k(1) == Approx(std::sqrt(3.0)).epsilon(1e-3));
  // Input gain b = 1/J: torque gains scale by J (same closed loop in angle).
  const Eigen::RowVector2d kj = DoubleIntegratorLqrGain(1e-4, 1.0 / 8.0, 0.1, 0.5, 40.0);
  const double q1 = 100.0, q2 = 4.0, r = 1.0 / 1600.0, J = 8.0;
  // p'' = u/J: with u = J a, R_a = r J^2: k_p = J sqrt(q1/(r J^2)) ...
  const double kp = std::sqrt(q1 / r);
  const double kv = std::sqrt(q2 / r + 2.0 * J * kp);
  CHECK(kj(0) == Approx(kp).epsilon(2e-3));
  CHECK(kj(1) == Approx(kv).epsilon(2e-3));
}

TEST_CASE("DARE rejects bad input and unstabilisable systems", "[control][lqr]") {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 2.0, 0.0, 0.0, 0.5;
  B << 0.0, 1.0;  // unstable mode 2.0 not reachable
  CHECK_THROWS_AS(SolveDare(A, B, Eigen::MatrixXd::Identity(2, 2), M1(1.0)),
                  std::invalid_argument);
  Eigen::MatrixXd A1 = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd B1(2, 1);
  B1 << 0, 1;
  CHECK_THROWS_AS(SolveDare(A1, B1, Eigen::MatrixXd::Identity(2, 2), M1(-1.0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(SolveDare(A1, B1, Eigen::MatrixXd::Identity(3, 3), M1(1.0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(DoubleIntegratorLqrGain(0.01, 1.0, 0.0, 1.0, 1.0), std::invalid_argument);
}
