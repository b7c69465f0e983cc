#include "vehicle_sim/environment.hpp"

#include <algorithm>
#include <cmath>

namespace fsvf::vsim {
namespace {
constexpr double kT0_K = 288.15;
constexpr double kP0_Pa = 101325.0;
constexpr double kLapse_Kpm = 0.0065;
constexpr double kR_JpkgK = 287.05287;
constexpr double kG0_mps2 = 9.80665;
constexpr double kFtPerM = 1.0 / 0.3048;
}  // namespace

AtmosphereSample IsaTroposphere(double altitude_m, double temperature_offset_K) {
  const double h = std::clamp(altitude_m, -1000.0, 11000.0);
  const double theta = 1.0 - kLapse_Kpm * h / kT0_K;
  AtmosphereSample s;
  s.pressure_Pa = kP0_Pa * std::pow(theta, kG0_mps2 / (kR_JpkgK * kLapse_Kpm));
  s.temperature_K = kT0_K * theta + temperature_offset_K;
  s.density_kgpm3 = s.pressure_Pa / (kR_JpkgK * s.temperature_K);
  return s;
}

Vec3 GustVelocity(const WindParams& wind, double t_s) {
  Vec3 v = Vec3::Zero();
  for (const GustParams& g : wind.gusts) {
    const double tau = t_s - g.start_s;
    if (tau < 0.0 || tau >= g.duration_s) continue;
    double shape = 1.0;
    if (g.shape == GustShape::kOneMinusCos) {
      // 1-cos ramps of ramp_s at both ends, flat in between.
      const double edge = std::min(tau, g.duration_s - tau);
      if (edge < g.ramp_s) shape = 0.5 * (1.0 - std::cos(kPi * edge / g.ramp_s));
    }
    v += shape * g.speed_mps * g.towards_I;
  }
  return v;
}

WindModel::WindModel(const WindParams& params, std::uint64_t seed) : params_(params), rng_(seed) {}

Vec3 WindModel::Step(TimeNs t_ns, TimeNs dt_ns, double height_m, const Vec3& v_I_mps) {
  const Vec3 mean = params_.steady_I_mps;
  const TurbulenceParams& tp = params_.turbulence;
  if (tp.enabled && tp.wind_speed_20ft_mps > 0.0) {
    // MIL-F-8785C / MIL-HDBK-1797 low altitude (h < 1000 ft), lengths and sigmas in ft:
    //   L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
    //   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
    const double h_ft = std::clamp(height_m * kFtPerM, 10.0, 1000.0);
    const double den = 0.177 + 0.000823 * h_ft;
    const double l_w_m = h_ft / kFtPerM;
    const double l_uv_m = h_ft / std::pow(den, 1.2) / kFtPerM;
    const double sigma_w = 0.1 * tp.wind_speed_20ft_mps * tp.scale;
    const double sigma_uv = sigma_w / std::pow(den, 0.4);
    // First-order Gauss-Markov per axis with correlation time L / V, discretised exactly.
    const double airspeed = std::max((v_I_mps - mean).norm(), tp.airspeed_min_mps);
    const double dt_s = NsToSeconds(dt_ns);
    const double a_uv = std::exp(-airspeed * dt_s / l_uv_m);
    const double a_w = std::exp(-airspeed * dt_s / l_w_m);
    const double n_u = normal_(rng_), n_v = normal_(rng_), n_w = normal_(rng_);
    if (!started_) {
      // Start from the stationary distribution, not from calm air.
      turb_w_ = Vec3(sigma_uv * n_u, sigma_uv * n_v, sigma_w * n_w);
      started_ = true;
    } else {
      turb_w_[0] = a_uv * turb_w_[0] + sigma_uv * std::sqrt(1.0 - a_uv * a_uv) * n_u;
      turb_w_[1] = a_uv * turb_w_[1] + sigma_uv * std::sqrt(1.0 - a_uv * a_uv) * n_v;
      turb_w_[2] = a_w * turb_w_[2] + sigma_w * std::sqrt(1.0 - a_w * a_w) * n_w;
    }
    // Wind frame: u along the horizontal mean wind (North if calm), v to its left, w Up.
    Vec3 u_dir(0.0, mean[1], mean[2]);
    if (u_dir.norm() < 1e-6) u_dir = Vec3(0.0, 0.0, 1.0);
    u_dir.normalize();
    const Vec3 up(1.0, 0.0, 0.0);
    const Vec3 v_dir = up.cross(u_dir);
    turb_I_mps_ = turb_w_[0] * u_dir + turb_w_[1] * v_dir + turb_w_[2] * up;
  }
  return mean + GustVelocity(params_, NsToSeconds(t_ns)) + turb_I_mps_;
}

}  // namespace fsvf::vsim
