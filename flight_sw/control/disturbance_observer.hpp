#pragma once
// Disturbance observer of the position loop: per I axis (Up, East, North) the model
//   v_{k+1} = v_k + dt (a_model_k + d_k),   d_{k+1} = d_k + w_k,   y_k = v_k + n_k
// with a_model the acceleration of the force the vehicle produces over the period (computed by the
// caller: measured thrust through the commanded vanes along the measured attitude, predicted drag,
// gravity). d is every acceleration the model does not explain (wind not passed in, drag, mass or
// thrust-line errors). The filter is the steady-state Kalman filter of this model; its gain comes from
// the dual discrete Riccati equation (SolveDare(A', C', Q, R)) with q_d / r = (omega dt)^4 / dt^2,
// which puts the poles at the continuous-equivalent Butterworth pair of natural frequency omega.
//
// The estimate is of a physical force, not of a tracking error: it does not depend on the reference,
// so it carries over mode changes (takeoff -> optimal -> landing) and replans unchanged, and it does
// not wind up when the command is clipped: the estimate is held (and the velocity re-seeded) after
// a period whose command was saturated, since the force model then no longer holds.
// It is bounded (max_horizontal/vertical_mps2), reset when control starts or after a gap in the
// samples (a gap under 1 s in flight only re-seeds the velocity), and held at zero until the vehicle
// is liftoff_height_m above where control started.
//
// Pure: the state is explicit (in, out); fixed-size Eigen only, no allocation.
#include <Eigen/Dense>

#include "common/math/types.hpp"
#include "common/time/time.hpp"
#include "flight_sw/control/control_params.hpp"

namespace fsvf::control {

struct DisturbanceObserverState {
  bool started = false;          ///< a first sample was taken (start altitude and time known)
  bool airborne = false;         ///< past the liftoff height: estimating
  bool start_airborne = false;   ///< at the next (re)start, estimate at once (control began in flight)
  TimeNs t_last_ns = 0;          ///< time of the last sample
  double r_up_start_m = 0.0;     ///< altitude where control started
  Vec3 v_I_mps = Vec3::Zero();   ///< after Correct: filtered velocity; after Predict: prediction
  Vec3 d_I_mps2 = Vec3::Zero();  ///< disturbance estimate (bounded), zero unless airborne
  bool model_valid = true;       ///< the last prediction's input was a command within the limits
};

/// Thrust gain estimate: produced / commanded thrust in steady state (1 nominal).
struct ThrustGainState {
  bool started = false;
  double thrust_model_N = 0.0;  ///< the design engine's response to the commands sent
  double gain = 1.0;            ///< filtered measured / modelled thrust, bounded [0.5, 1.2]
};

/// One period of the thrust gain estimate (pure). thrust_sent_N: the command sent this period;
/// thrust_meas_N: the measured (produced) thrust at its start; update: estimate this period
/// (airborne, command not clipped). The model follows the commands through the design engine's
/// first-order lag (time_constant_s, exact discretisation) and rate limit; the ratio is taken only
/// near steady state (model within 2 % of the command), filtered with filter_time_constant_s.
[[nodiscard]] ThrustGainState UpdateThrustGain(const ThrustGainState& s, double thrust_sent_N,
                                               double thrust_meas_N, bool update,
                                               double engine_time_constant_s,
                                               double engine_rate_max_Nps,
                                               double filter_time_constant_s, double period_s);

class DisturbanceObserver {
 public:
  /// Solves the dual Riccati equation; throws ConfigError / std::invalid_argument on bad parameters.
  DisturbanceObserver(const DisturbanceObserverParams& params, double period_s);

  /// Measurement update with the sample at t_ns (position for the liftoff check, velocity).
  /// (Re)starts the estimate on the first sample or when t_ns is not one period after the last
  /// (in flight and under 1 s late: keeps the estimate, re-seeds the velocity).
  [[nodiscard]] DisturbanceObserverState Correct(const DisturbanceObserverState& s, TimeNs t_ns,
                                                 const Vec3& r_I_m, const Vec3& v_I_mps) const;

  /// Time update over one period with the modelled acceleration of that period. model_valid =
  /// false (the command was clipped: the attitude may not follow the desired force): the next
  /// Correct holds the estimate and re-seeds the velocity (conditional integration, anti-windup).
  [[nodiscard]] DisturbanceObserverState Predict(const DisturbanceObserverState& s,
                                                 const Vec3& a_model_I_mps2,
                                                 bool model_valid = true) const;

  /// Filter gain M = P C' / (C P C' + R) on the innovation: [velocity, disturbance 1/s].
  [[nodiscard]] const Eigen::Vector2d& FilterGain() const { return m_; }
  /// A priori error covariance of the normalised model (the DARE solution).
  [[nodiscard]] const Eigen::Matrix2d& Covariance() const { return p_; }
  [[nodiscard]] const DisturbanceObserverParams& Params() const { return params_; }

 private:
  DisturbanceObserverParams params_;
  double period_s_;
  Eigen::Vector2d m_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Zero();
};

}  // namespace fsvf::control
