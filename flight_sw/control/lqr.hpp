#pragma once
// Discrete-time LQR: the discrete algebraic Riccati equation (DARE) solved by the structure-preserving
// doubling algorithm (SDA), with a convergence check and a residual check.
//
//   X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q,   K = (R + B'XB)^-1 B'XA,   u = -K x
//
// Start-up code only (dynamic-size Eigen, may allocate, throws std::invalid_argument on bad data or
// when no stabilising solution exists). The cyclic path uses the fixed-size gains it returns.
#include <Eigen/Dense>

namespace fsvf::control {

struct DareResult {
  Eigen::MatrixXd X;        ///< stabilising solution (symmetric, positive semi-definite)
  Eigen::MatrixXd K;        ///< optimal gain, u = -K x
  int iterations = 0;       ///< doubling steps
  double residual = 0;      ///< max |DARE(X)| / max(1, |X|)
  double spectral_radius = 0;  ///< max |eig(A - B K)| (< 1)
};

struct DareOptions {
  int max_iterations = 100;   ///< SDA converges quadratically: ~10-30 steps in practice
  double tol = 1e-13;         ///< relative change of X between steps
  double residual_tol = 1e-8; ///< accepted relative DARE residual
};

/// Solves the DARE for (A, B, Q, R). Q symmetric PSD, R symmetric PD, (A, B) stabilisable,
/// (Q^1/2, A) detectable. Throws std::invalid_argument otherwise or on non-convergence.
[[nodiscard]] DareResult SolveDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                   const DareOptions& options = {});

/// DARE residual A'XA - A'XB (R + B'XB)^-1 B'XA + Q - X (for checks and tests).
[[nodiscard]] Eigen::MatrixXd DareResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                           const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                           const Eigen::MatrixXd& X);

/// Double integrator x = [p, v], p'' = b u, discretised exactly with a zero-order hold of dt.
struct DiscreteDoubleIntegrator {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;
};
[[nodiscard]] DiscreteDoubleIntegrator DiscretizeDoubleIntegrator(double dt_s, double b);

/// LQR gain [k_p, k_v] of a ZOH double integrator p'' = b u with Bryson weights
/// Q = diag(1/p_max^2, 1/v_max^2), R = 1/u_max^2 (u = -k_p p - k_v v).
[[nodiscard]] Eigen::RowVector2d DoubleIntegratorLqrGain(double dt_s, double b, double p_max,
                                                         double v_max, double u_max);

}  // namespace fsvf::control
