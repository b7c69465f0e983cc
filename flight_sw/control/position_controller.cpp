#include "flight_sw/control/position_controller.hpp"

#include <algorithm>
#include <cmath>

#include "common/math/rotation.hpp"
#include "flight_sw/control/drag_model.hpp"
#include "flight_sw/control/lqr.hpp"

namespace fsvf::control {

PositionController::PositionController(const VehicleParams& design_model,
                                       const ControlParams& params)
    : vehicle_(design_model), params_(params) {
  ValidateControlParams(params_);
  if (!(vehicle_.mass.mass_wet_kg > 0.0)) throw ConfigError("control: design model mass <= 0");
  const auto& h = params_.horizontal;
  const auto& v = params_.vertical;
  k_horizontal_ =
      DoubleIntegratorLqrGain(params_.period_s, 1.0, h.r_scale_m, h.v_scale_mps, h.a_scale_mps2);
  k_vertical_ =
      DoubleIntegratorLqrGain(params_.period_s, 1.0, v.r_scale_m, v.v_scale_mps, v.a_scale_mps2);
}

double PositionController::Mass(const gnc::NavState& nav) const {
  return nav.mass_kg > 0.0 ? nav.mass_kg : vehicle_.mass.mass_wet_kg;
}

Vec3 LimitForce(const Vec3& force_I_N, double tilt_max_rad, double thrust_min_N,
                double thrust_max_N, bool* tilt_limited, bool* thrust_limited) {
  Vec3 f = force_I_N;
  bool tilt_lim = false;
  bool thrust_lim = false;
  const double t_lo = std::max(thrust_min_N, 0.0);
  const double t_hi = std::max(thrust_max_N, t_lo);
  // Thrust can only push up: keep a minimum vertical component (idle thrust at the cone edge).
  const double up_min = std::max(t_lo * std::cos(tilt_max_rad), 1e-6);
  if (f.x() < up_min) {
    f.x() = up_min;
    thrust_lim = true;
  }
  if (f.x() > t_hi) {
    f.x() = t_hi;
    thrust_lim = true;
  }
  const double h = std::hypot(f.y(), f.z());
  double h_max = std::tan(tilt_max_rad) * f.x();
  if (h > h_max) tilt_lim = true;
  // Magnitude above the maximum: the vertical component has priority.
  const double h_room = std::sqrt(std::max(0.0, t_hi * t_hi - f.x() * f.x()));
  if (h_room < h_max) {
    if (h > h_room) thrust_lim = true;
    h_max = h_room;
  }
  if (h > h_max) {
    const double s = h_max / h;
    f.y() *= s;
    f.z() *= s;
  }
  const double n = f.norm();
  if (n < t_lo) {
    f *= t_lo / n;
    thrust_lim = true;
  }
  *tilt_limited = tilt_lim;
  *thrust_limited = thrust_lim;
  return f;
}

PositionOutput PositionController::Step(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                        const gnc::EngineLimits& limits,
                                        const Vec3& wind_est_I_mps,
                                        const Vec3& disturbance_est_I_mps2) const {
  PositionOutput out;
  const double m = Mass(nav);
  const Vec3 e_r = ref.r_I_m - nav.r_I_m;
  const Vec3 e_v = ref.v_I_mps - nav.v_I_mps;
  // k_r e_r + k_v e_v = k_v (dv_r + e_v) with the velocity correction dv_r = (k_r / k_v) e_r,
  // which is bounded (a large error is closed at a bounded speed, not by overshooting).
  double dv_up = k_vertical_(0) / k_vertical_(1) * e_r.x();
  dv_up = std::clamp(dv_up, -params_.vertical_closing_speed_max_mps,
                     params_.vertical_closing_speed_max_mps);
  Eigen::Vector2d dv_h = (k_horizontal_(0) / k_horizontal_(1)) * Eigen::Vector2d(e_r.y(), e_r.z());
  const double dv_h_norm = dv_h.norm();
  if (dv_h_norm > params_.horizontal_closing_speed_max_mps) {
    dv_h *= params_.horizontal_closing_speed_max_mps / dv_h_norm;
  }
  Vec3 a_cmd = ref.a_I_mps2;
  a_cmd.x() += k_vertical_(1) * (dv_up + e_v.x());
  a_cmd.y() += k_horizontal_(1) * (dv_h.x() + e_v.y());
  a_cmd.z() += k_horizontal_(1) * (dv_h.y() + e_v.z());
  out.accel_cmd_I_mps2 = a_cmd;
  const Vec3 g_I(-params_.gravity_mps2, 0.0, 0.0);
  // The estimated disturbance is cancelled like gravity: the feedback then sees the nominal plant.
  Vec3 f = m * (a_cmd - disturbance_est_I_mps2 - g_I);
  if (params_.drag_feedforward) {
    // Ram drag scales with the thrust; the measured one if available, else the undragged demand.
    const double thrust_N = nav.thrust_N > 0.0 ? nav.thrust_N : f.norm();
    const DragPrediction d =
        PredictDrag(vehicle_.aero, params_.air_density_kgpm3, DcmBodyToInertial(nav.q_BI),
                    nav.v_I_mps - wind_est_I_mps, thrust_N);
    out.drag_pred_I_N = d.force_I_N;
    f -= d.force_I_N;
  }
  out.force_des_I_N = LimitForce(f, params_.tilt_max_rad, limits.thrust_min_N, limits.thrust_max_N,
                                 &out.tilt_limited, &out.thrust_limited);
  return out;
}

}  // namespace fsvf::control
