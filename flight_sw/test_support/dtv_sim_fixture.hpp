#pragma once
// Test fixture: a 6-DoF truth model written independently of the controller's own helpers (own
// quaternion algebra, own thrust/torque geometry): rigid body, thrust through the vanes, first-order
// engine and vane lags with rate limits, fuel burn, aero + ram drag in a steady wind. Fixed-step RK4
// at 1 ms with the controller sampled at 100 Hz (zero-order hold), like the simulator's lockstep.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "common/params/vehicle_params.hpp"
#include "flight_sw/control/controller.hpp"

namespace fsvf::control::testsim {

/// The DTV design model (single engine) shared by the flight-software tests.
[[nodiscard]] VehicleParams DtvParams();

struct SimState {
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  Quat q_BI = Quat(1, 0, 0, 0);
  Vec3 w_B_radps = Vec3::Zero();
  double thrust_N = 0;
  Vec3 vanes_rad = Vec3::Zero();  // pitch, yaw, roll
  double mass_kg = 0;
};

struct SimOptions {
  bool actuator_lags = true;  // false: thrust and vanes follow the command instantly
  Vec3 wind_I_mps = Vec3::Zero();
  double rho_kgpm3 = 1.225;
  double g_mps2 = 9.80665;
  bool drag = true;
  /// A constant external force (a wind the controller is not told of, a mass error): the
  /// disturbance the flight software's observer must estimate. Zero: none.
  Vec3 disturbance_force_I_N = Vec3::Zero();
  /// Hidden thrust efficiency (produced / gross; the measured thrust is the produced one, as in
  /// vehicle_sim's dispersion). 1: nominal.
  double thrust_efficiency = 1.0;
};

// Own Hamilton product and vector rotation (independent of common/math).
inline Quat Mul(const Quat& a, const Quat& b) {
  return Quat(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}
inline Vec3 BodyToInertial(const Quat& q, const Vec3& v_B) {
  const Quat p = Mul(Mul(q, Quat(0, v_B.x(), v_B.y(), v_B.z())), Quat(q[0], -q[1], -q[2], -q[3]));
  return p.tail<3>() / q.squaredNorm();
}
inline Vec3 InertialToBody(const Quat& q, const Vec3& v_I) {
  const Quat p = Mul(Mul(Quat(q[0], -q[1], -q[2], -q[3]), Quat(0, v_I.x(), v_I.y(), v_I.z())), q);
  return p.tail<3>() / q.squaredNorm();
}
inline double Tilt(const Quat& q) {
  return std::acos(std::clamp(BodyToInertial(q, Vec3(1, 0, 0)).x(), -1.0, 1.0));
}

class Sim {
 public:
  Sim(const VehicleParams& p, const SimOptions& o) : p_(p), o_(o) {}

  // Thrust force in B and the torque it produces about the CoM, from the vane geometry.
  [[nodiscard]] static Vec3 JetForce_B(double thrust_N, double dp, double dy) {
    return thrust_N * Vec3(std::cos(dp) * std::cos(dy), std::sin(dy), -std::sin(dp) * std::cos(dy));
  }
  [[nodiscard]] Vec3 JetTorque_B(double thrust_N, double dp, double dy, double dr) const {
    const Vec3 arm(-p_.engine.lever_thrust_m, 0, 0);
    return arm.cross(JetForce_B(thrust_N, dp, dy)) + Vec3(p_.vanes.roll_gain_m * thrust_N * dr, 0, 0);
  }

  // Thrust produced from the gross (engine) thrust: vane drag loss nu_D (dp^2 + dy^2) / dmax^2,
  // capped at nu_D (eq. 18, as in vehicle_sim).
  [[nodiscard]] double Produced(double gross_N, const Vec3& vanes) const {
    const double dmax = p_.vanes.deflection_max_rad;
    const double loss = std::min(
        p_.engine.nu_D * (vanes.x() * vanes.x() + vanes.y() * vanes.y()) / (dmax * dmax), p_.engine.nu_D);
    return o_.thrust_efficiency * gross_N * (1.0 - loss);
  }
  /// Torque about the CoM of the gross thrust through the vanes (vane loss included).
  [[nodiscard]] Vec3 GrossJetTorque_B(double gross_N, double dp, double dy, double dr) const {
    return JetTorque_B(Produced(gross_N, Vec3(dp, dy, 0)), dp, dy, dr);
  }

  struct Deriv {
    Vec3 dr, dv;
    Quat dq;
    Vec3 dw;
    double dT = 0;
    Vec3 dvanes;
    double dm = 0;
  };

  [[nodiscard]] Deriv F(const SimState& s, double t_cmd, const Vec3& vane_cmd) const {
    Deriv d;
    const double t_prod = Produced(s.thrust_N, s.vanes_rad);
    const Vec3 f_jet_B = JetForce_B(t_prod, s.vanes_rad.x(), s.vanes_rad.y());
    Vec3 f_aero_B = Vec3::Zero();
    Vec3 f_ram_B = Vec3::Zero();
    if (o_.drag) {
      const Vec3 va = InertialToBody(s.q_BI, s.v_I_mps - o_.wind_I_mps);
      const Vec3 vp(0, va.y(), va.z());
      f_aero_B = -0.5 * o_.rho_kgpm3 * va.norm() *
                 Vec3(p_.aero.cd_area_axial_m2 * va.x(), p_.aero.cd_area_lateral_m2 * va.y(),
                      p_.aero.cd_area_lateral_m2 * va.z());
      f_ram_B = -p_.aero.ram_drag_s_per_m * Produced(s.thrust_N, s.vanes_rad) * vp;
    }
    d.dr = s.v_I_mps;
    d.dv = BodyToInertial(s.q_BI, f_jet_B + f_aero_B + f_ram_B) / s.mass_kg +
           Vec3(-o_.g_mps2, 0, 0) + o_.disturbance_force_I_N / s.mass_kg;
    d.dq = 0.5 * Mul(s.q_BI, Quat(0, s.w_B_radps.x(), s.w_B_radps.y(), s.w_B_radps.z()));
    const Vec3 J = p_.mass.inertia_diag_kgm2;
    const Vec3 tau = JetTorque_B(t_prod, s.vanes_rad.x(), s.vanes_rad.y(), s.vanes_rad.z()) +
                     Vec3(p_.aero.lever_pressure_m, 0, 0).cross(f_aero_B + f_ram_B);
    const Vec3 w = s.w_B_radps;
    d.dw = (tau - w.cross(J.cwiseProduct(w))).cwiseQuotient(J);
    if (o_.actuator_lags) {
      const double rt = p_.engine.thrust_rate_max_Nps;
      d.dT = std::clamp((t_cmd - s.thrust_N) / p_.engine.time_constant_s, -rt, rt);
      const double rv = p_.vanes.rate_max_radps;
      for (int i = 0; i < 3; ++i) {
        d.dvanes(i) = std::clamp((vane_cmd(i) - s.vanes_rad(i)) / p_.vanes.time_constant_s, -rv, rv);
      }
    } else {
      d.dT = 0;
      d.dvanes = Vec3::Zero();
    }
    d.dm = -p_.engine.alpha_s_per_m * s.thrust_N;
    return d;
  }

  static SimState Add(const SimState& s, const Deriv& d, double h) {
    SimState o = s;
    o.r_I_m += h * d.dr;
    o.v_I_mps += h * d.dv;
    o.q_BI += h * d.dq;
    o.w_B_radps += h * d.dw;
    o.thrust_N += h * d.dT;
    o.vanes_rad += h * d.dvanes;
    o.mass_kg += h * d.dm;
    return o;
  }

  void Rk4(SimState& s, double t_cmd, const Vec3& vane_cmd, double h) const {
    if (!o_.actuator_lags) {
      s.thrust_N = t_cmd;
      s.vanes_rad = vane_cmd;
    }
    const Deriv k1 = F(s, t_cmd, vane_cmd);
    const Deriv k2 = F(Add(s, k1, 0.5 * h), t_cmd, vane_cmd);
    const Deriv k3 = F(Add(s, k2, 0.5 * h), t_cmd, vane_cmd);
    const Deriv k4 = F(Add(s, k3, h), t_cmd, vane_cmd);
    SimState n = s;
    n = Add(n, k1, h / 6.0);
    n = Add(n, k2, h / 3.0);
    n = Add(n, k3, h / 3.0);
    n = Add(n, k4, h / 6.0);
    n.q_BI.normalize();
    s = n;
  }

 private:
  VehicleParams p_;
  SimOptions o_;
};

struct Sample {
  double t_s;
  SimState s;
  ControlOutput u;
};

namespace detail {
// One loop for both overloads below: Ctrl is Controller (stateful Step) or const Controller.
template <class Ctrl>
std::vector<Sample> RunClosedLoopImpl(
    const VehicleParams& p, Ctrl& ctrl, const SimOptions& o, SimState s, double duration_s,
    const std::function<gnc::PositionReference(double, const gnc::NavState&)>& ref_fn,
    const Vec3& wind_est_I_mps, std::optional<double> landing_pad_up_m) {
  const Sim sim(p, o);
  const double period_s = ctrl.Params().period_s;
  const int substeps = static_cast<int>(std::lround(period_s / 1e-3));
  const double h = period_s / substeps;
  const int n = static_cast<int>(std::lround(duration_s / period_s));
  const gnc::EngineLimits lim{p.engine.thrust_min_N, p.engine.thrust_max_N, p.vanes.deflection_max_rad};
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = k * period_s;
    gnc::NavState nav;
    nav.t_ns = SecondsToNs(t);
    nav.r_I_m = s.r_I_m;
    nav.v_I_mps = s.v_I_mps;
    nav.q_BI = s.q_BI;
    nav.w_B_radps = s.w_B_radps;
    nav.mass_kg = s.mass_kg;
    nav.thrust_N = o.thrust_efficiency * s.thrust_N;  // measured = produced (before vane loss)
    std::optional<double> height_m;
    if (landing_pad_up_m) height_m = nav.r_I_m.x() - *landing_pad_up_m;
    const ControlOutput u = ctrl.Step(ref_fn(t, nav), nav, lim, wind_est_I_mps, height_m);
    out.push_back({t, s, u});
    if (k == n) break;
    const Vec3 vane_cmd(u.vane_pitch_rad, u.vane_yaw_rad, u.vane_roll_rad);
    for (int i = 0; i < substeps; ++i) sim.Rk4(s, u.thrust_cmd_N, vane_cmd, h);
  }
  return out;
}
}  // namespace detail

/// Closed loop: controller at period_s, RK4 at 1 ms. ref_fn(t_s, nav) gives the reference.
/// The controller's stateful Step is called once per period, as the flight software does: its
/// disturbance observer runs (it waits for liftoff_height_m of climb unless
/// ResetDisturbanceEstimate(true) was called). landing_pad_up_m: given, the controller is told the
/// height above that pad level, as landing guidance does (touchdown attitude).
inline std::vector<Sample> RunClosedLoop(
    const VehicleParams& p, Controller& ctrl, const SimOptions& o, SimState s, double duration_s,
    const std::function<gnc::PositionReference(double, const gnc::NavState&)>& ref_fn,
    const Vec3& wind_est_I_mps = Vec3::Zero(),
    std::optional<double> landing_pad_up_m = std::nullopt) {
  return detail::RunClosedLoopImpl(p, ctrl, o, std::move(s), duration_s, ref_fn, wind_est_I_mps,
                                   landing_pad_up_m);
}

/// The same with a const controller: the LQR chain with the disturbance estimate held as it is
/// (zero for a new controller). Kept for the tests of the chain alone.
inline std::vector<Sample> RunClosedLoop(
    const VehicleParams& p, const Controller& ctrl, const SimOptions& o, SimState s,
    double duration_s,
    const std::function<gnc::PositionReference(double, const gnc::NavState&)>& ref_fn,
    const Vec3& wind_est_I_mps = Vec3::Zero(),
    std::optional<double> landing_pad_up_m = std::nullopt) {
  return detail::RunClosedLoopImpl(p, ctrl, o, std::move(s), duration_s, ref_fn, wind_est_I_mps,
                                   landing_pad_up_m);
}

inline SimState HoverState(const VehicleParams& p, const Vec3& r_I_m, double g_mps2 = 9.80665) {
  SimState s;
  s.r_I_m = r_I_m;
  s.mass_kg = p.mass.mass_wet_kg;
  s.thrust_N = s.mass_kg * g_mps2;
  return s;
}

}  // namespace fsvf::control::testsim
