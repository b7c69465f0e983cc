#include "flight_sw/control/lqr.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace fsvf::control {

namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("SolveDare: " + what);
}

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace

Eigen::MatrixXd DareResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                             const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd S = R + B.transpose() * X * B;
  const Eigen::MatrixXd BtXA = B.transpose() * X * A;
  return A.transpose() * X * A - BtXA.transpose() * S.ldlt().solve(BtXA) + Q - X;
}

DareResult SolveDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const DareOptions& options) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Require(n > 0 && A.cols() == n, "A must be square");
  Require(B.rows() == n && m > 0, "B must have as many rows as A");
  Require(Q.rows() == n && Q.cols() == n, "Q must be n x n");
  Require(R.rows() == m && R.cols() == m, "R must be m x m");
  Require(A.allFinite() && B.allFinite() && Q.allFinite() && R.allFinite(), "non-finite entry");
  Require(MaxAbs(Q - Q.transpose()) <= 1e-12 * std::max(1.0, MaxAbs(Q)), "Q not symmetric");
  Require(MaxAbs(R - R.transpose()) <= 1e-12 * std::max(1.0, MaxAbs(R)), "R not symmetric");
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eq(Q);
    Require(eq.eigenvalues().minCoeff() >= -1e-12 * std::max(1.0, MaxAbs(Q)), "Q not PSD");
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> er(R);
    Require(er.eigenvalues().minCoeff() > 0.0, "R not positive definite");
  }

  // Structure-preserving doubling (Chu, Fan, Lin 2005): H_k -> X quadratically.
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = B * R.ldlt().solve(B.transpose());
  Eigen::MatrixXd Hk = Q;
  DareResult res;
  bool converged = false;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const Eigen::MatrixXd W = I + Gk * Hk;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(W);
    const Eigen::MatrixXd WinvA = lu.solve(Ak);
    const Eigen::MatrixXd WinvG = lu.solve(Gk);
    Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * WinvA;
    Eigen::MatrixXd Gn = Gk + Ak * WinvG * Ak.transpose();
    Eigen::MatrixXd An = Ak * WinvA;
    Hn = 0.5 * (Hn + Hn.transpose());  // keep symmetric against round-off
    Gn = 0.5 * (Gn + Gn.transpose());
    Require(Hn.allFinite(), "doubling diverged (not stabilisable/detectable?)");
    const double change = MaxAbs(Hn - Hk) / std::max(1.0, MaxAbs(Hn));
    Ak = std::move(An);
    Gk = std::move(Gn);
    Hk = std::move(Hn);
    res.iterations = it;
    if (change <= options.tol) {
      converged = true;
      break;
    }
  }
  Require(converged, "no convergence in " + std::to_string(options.max_iterations) + " steps");

  res.X = Hk;
  const Eigen::MatrixXd S = R + B.transpose() * res.X * B;
  res.K = S.ldlt().solve(B.transpose() * res.X * A);
  res.residual = MaxAbs(DareResidual(A, B, Q, R, res.X)) / std::max(1.0, MaxAbs(res.X));
  Require(res.residual <= options.residual_tol,
          "residual " + std::to_string(res.residual) + " above tolerance");
  const Eigen::MatrixXd Acl = A - B * res.K;
  res.spectral_radius = Acl.eigenvalues().cwiseAbs().maxCoeff();
  Require(res.spectral_radius < 1.0, "closed loop not stable (not stabilisable/detectable?)");
  return res;
}

DiscreteDoubleIntegrator DiscretizeDoubleIntegrator(double dt_s, double b) {
  DiscreteDoubleIntegrator d;
  d.A << 1.0, dt_s, 0.0, 1.0;
  d.B << 0.5 * dt_s * dt_s * b, dt_s * b;
  return d;
}

Eigen::RowVector2d DoubleIntegratorLqrGain(double dt_s, double b, double p_max, double v_max,
                                           double u_max) {
  if (!(dt_s > 0.0) || !(b > 0.0) || !(p_max > 0.0) || !(v_max > 0.0) || !(u_max > 0.0) ||
      !std::isfinite(dt_s + b + p_max + v_max + u_max)) {
    throw std::invalid_argument("DoubleIntegratorLqrGain: dt, b and the Bryson scales must be > 0");
  }
  const DiscreteDoubleIntegrator d = DiscretizeDoubleIntegrator(dt_s, b);
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = 1.0 / (p_max * p_max);
  Q(1, 1) = 1.0 / (v_max * v_max);
  Eigen::Matrix<double, 1, 1> R;
  R(0, 0) = 1.0 / (u_max * u_max);
  const DareResult r = SolveDare(d.A, d.B, Q, R);
  return r.K;
}

}  // namespace fsvf::control
