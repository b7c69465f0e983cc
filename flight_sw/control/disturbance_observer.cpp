#include "flight_sw/control/disturbance_observer.hpp"

#include <algorithm>
#include <cmath>

#include "flight_sw/control/lqr.hpp"

namespace fsvf::control {
namespace {
constexpr double kMaxGapInFlight_s = 1.0;
}  // namespace

DisturbanceObserver::DisturbanceObserver(const DisturbanceObserverParams& params, double period_s)
    : params_(params), period_s_(period_s) {
  if (!(std::isfinite(period_s) && period_s > 0.0)) throw ConfigError("control: period_s <= 0");
  if (!(params.bandwidth_radps > 0.0 && params.bandwidth_radps * period_s <= 0.5)) {
    throw ConfigError("control: disturbance_observer.bandwidth_radps out of range");
  }
  // Model x = [v, d]: A = [1 dt; 0 1], C = [1 0]; process noise on d only, R = 1 (normalised).
  const double dt = period_s;
  Eigen::MatrixXd A(2, 2), C(1, 2), Q = Eigen::MatrixXd::Zero(2, 2), R(1, 1);
  A << 1.0, dt, 0.0, 1.0;
  C << 1.0, 0.0;
  // Continuous equivalent v' = d, d' = w (q), y = v + n (r): Kalman poles omega e^{+-j 3pi/4}
  // with omega^4 = q / r; sampled: Q_d = q dt, R_d = r / dt.
  const double w = params.bandwidth_radps;
  Q(1, 1) = std::pow(w * dt, 4) / (dt * dt);
  R(0, 0) = 1.0;
  const DareResult dual = SolveDare(A.transpose(), C.transpose(), Q, R);
  p_ = dual.X;
  const double s = p_(0, 0) + 1.0;  // C P C' + R
  m_ = Eigen::Vector2d(p_(0, 0), p_(1, 0)) / s;
}

DisturbanceObserverState DisturbanceObserver::Correct(const DisturbanceObserverState& s,
                                                      TimeNs t_ns, const Vec3& r_I_m,
                                                      const Vec3& v_I_mps) const {
  DisturbanceObserverState o = s;
  const TimeNs period_ns = SecondsToNs(period_s_);
  const bool consecutive = s.started && t_ns > s.t_last_ns &&
                           t_ns - s.t_last_ns <= period_ns + period_ns / 2;
  o.t_last_ns = t_ns;
  if (!consecutive && s.started && s.airborne && t_ns > s.t_last_ns &&
      t_ns - s.t_last_ns < SecondsToNs(kMaxGapInFlight_s)) {
    // A few samples lost in flight (invalid input): the force is still there; re-seed the velocity.
    o.v_I_mps = v_I_mps;
    return o;
  }
  if (!consecutive) {
    // Control (re)starts: the estimate starts from rest, on the ground unless told otherwise.
    o.started = true;
    o.airborne = s.start_airborne;
    o.r_up_start_m = r_I_m.x();
    o.v_I_mps = v_I_mps;
    o.d_I_mps2 = Vec3::Zero();
    return o;
  }
  if (!o.airborne) {
    o.v_I_mps = v_I_mps;
    o.d_I_mps2 = Vec3::Zero();
    o.airborne = r_I_m.x() - s.r_up_start_m > params_.liftoff_height_m;
    return o;  // the first update comes with the next sample, after a prediction from this one
  }
  if (!s.model_valid) {
    o.v_I_mps = v_I_mps;  // hold the estimate: the last period's force is not known
    return o;
  }
  const Vec3 innovation = v_I_mps - s.v_I_mps;
  o.v_I_mps = s.v_I_mps + m_(0) * innovation;
  Vec3 d = s.d_I_mps2 + m_(1) * innovation;
  // Bounded estimate: the clamp is on the state itself, so it cannot wind up beyond the bound.
  d.x() = std::clamp(d.x(), -params_.max_vertical_mps2, params_.max_vertical_mps2);
  const double h = std::hypot(d.y(), d.z());
  if (h > params_.max_horizontal_mps2) {
    d.y() *= params_.max_horizontal_mps2 / h;
    d.z() *= params_.max_horizontal_mps2 / h;
  }
  o.d_I_mps2 = d;
  return o;
}

ThrustGainState UpdateThrustGain(const ThrustGainState& s, double thrust_sent_N,
                                double thrust_meas_N, bool update, double engine_time_constant_s,
                                double engine_rate_max_Nps, double filter_time_constant_s,
                                double period_s) {
  ThrustGainState o = s;
  if (!o.started) {
    o.started = true;
    o.thrust_model_N = thrust_meas_N;  // the engine as it is when control starts
  }
  // Ratio at the start of the period (the measurement and the model of the same instant).
  if (update && filter_time_constant_s > 0.0 && o.thrust_model_N > 0.0 && thrust_meas_N > 0.0 &&
      std::abs(thrust_sent_N - o.thrust_model_N) <= 0.02 * o.thrust_model_N) {
    const double k = 1.0 - std::exp(-period_s / filter_time_constant_s);
    o.gain = std::clamp(o.gain + k * (thrust_meas_N / o.thrust_model_N - o.gain), 0.5, 1.2);
  }
  const double a = engine_time_constant_s > 0.0 ? 1.0 - std::exp(-period_s / engine_time_constant_s) : 1.0;
  double step_N = a * (thrust_sent_N - o.thrust_model_N);
  if (engine_rate_max_Nps > 0.0) {
    const double max_step_N = engine_rate_max_Nps * period_s;
    step_N = std::clamp(step_N, -max_step_N, max_step_N);
  }
  o.thrust_model_N += step_N;
  return o;
}

DisturbanceObserverState DisturbanceObserver::Predict(const DisturbanceObserverState& s,
                                                      const Vec3& a_model_I_mps2,
                                                      bool model_valid) const {
  DisturbanceObserverState o = s;
  o.model_valid = model_valid;
  if (s.airborne) o.v_I_mps = s.v_I_mps + period_s_ * (a_model_I_mps2 + s.d_I_mps2);
  return o;
}

}  // namespace fsvf::control
