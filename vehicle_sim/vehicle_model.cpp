#include "vehicle_sim/vehicle_model.hpp"

#include <algorithm>
#include <cmath>

#include "common/math/rotation.hpp"
#include "vehicle_sim/environment.hpp"

namespace fsvf::vsim {
namespace {

double Clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

// First-order lag towards `target` with a rate limit (eq. 17).
double LagRate(double x, double target, double tau, double rate) {
  return Clamp((target - x) / tau, -rate, rate);
}

struct Kinetics {
  Mat3 R_IB;
  ModelForces f;
};

// Forces and moments in B at state x (eq. 8, 9a, 9b, 16, 18).
void ComputeForces(const double* x, const ModelInput& in, const ModelParams& p, Kinetics& k) {
  const Quat q(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]);
  k.R_IB = DcmBodyToInertial(q / q.norm());
  const double h_m = std::max(x[kPos], 0.0);
  ModelForces& f = k.f;

  // Propulsion: deflections clamped to the available limit (mechanical stop), vane drag loss
  // nu_D (dp^2 + dy^2) / dmax^2 capped at nu_D (eq. 18), efficiency: the fault's factor times the
  // hidden dispersion (produced thrust = efficiency x gross thrust; fuel flows from the gross).
  const double lim = in.vane_max_rad;
  const double dp = Clamp(x[kVanePitch], -lim, lim);
  const double dy = Clamp(x[kVaneYaw], -lim, lim);
  const double dr = Clamp(x[kVaneRoll], -lim, lim);
  const double dmax2 = p.vane_design_max_rad * p.vane_design_max_rad;
  f.vane_loss_fraction = std::min(p.nu_D * (dp * dp + dy * dy) / dmax2, p.nu_D);
  f.thrust_N = p.thrust_efficiency * in.efficiency * std::max(x[kThrustGross], 0.0) *
               (1.0 - f.vane_loss_fraction);
  f.thrust_B_N = f.thrust_N * ThrustDirectionBody(dp, dy);
  f.thrust_max_at_h_N = in.thrust_max_N * (1.0 - p.beta_per_m * h_m);

  // Aerodynamics at the CoP: drag (9a) split axial/lateral, ram drag (9b) across the thrust axis.
  const Vec3 v_I(x[kVel], x[kVel + 1], x[kVel + 2]);
  const Vec3 v_air_B = k.R_IB.transpose() * (v_I - in.wind_I_mps);
  f.v_air_B_mps = v_air_B;
  f.density_kgpm3 = IsaTroposphere(p.pad_altitude_m + h_m, p.temperature_offset_K).density_kgpm3;
  const double qbar = 0.5 * f.density_kgpm3 * v_air_B.norm();
  f.aero_B_N = Vec3(-qbar * p.cd_area_axial_m2 * v_air_B[0],
                    -(qbar * p.cd_area_lateral_m2 + p.ram_drag_s_per_m * f.thrust_N) * v_air_B[1],
                    -(qbar * p.cd_area_lateral_m2 + p.ram_drag_s_per_m * f.thrust_N) * v_air_B[2]);

  // Moments (eq. 8): thrust acts at -l_T x_B, aero at +l_P x_B; roll from differential vanes.
  const Vec3 lever_T(-p.lever_thrust_m, 0.0, 0.0);
  const Vec3 lever_P(p.lever_pressure_m, 0.0, 0.0);
  f.moment_B_Nm = lever_T.cross(f.thrust_B_N) + lever_P.cross(f.aero_B_N) +
                  Vec3(p.roll_gain_m * f.thrust_N * dr, 0.0, 0.0);
  f.specific_force_I_mps2 = k.R_IB * (f.thrust_B_N + f.aero_B_N) / x[kMass];
}

}  // namespace

ModelParams MakeModelParams(const VehicleParams& v, const EnvironmentParams& env,
                            const DispersionParams& disp) {
  ModelParams p;
  p.mass_dry_kg = v.mass.mass_dry_kg;
  p.gravity_mps2 = env.gravity_mps2;
  p.inertia_kgm2 = v.mass.inertia_diag_kgm2 * disp.inertia_scale;
  // CoM moved by +d along x_B (towards the nose): the thrust point is d further away, the CoP d closer.
  p.lever_thrust_m = v.engine.lever_thrust_m + disp.com_offset_m;
  p.lever_pressure_m = v.aero.lever_pressure_m + disp.cop_offset_m - disp.com_offset_m;
  p.cd_area_axial_m2 = v.aero.cd_area_axial_m2 * disp.drag_scale * disp.cd_axial_scale;
  p.cd_area_lateral_m2 = v.aero.cd_area_lateral_m2 * disp.drag_scale * disp.cd_lateral_scale;
  p.ram_drag_s_per_m = v.aero.ram_drag_s_per_m;
  p.alpha_s_per_m = v.engine.alpha_s_per_m * disp.tsfc_scale;
  p.beta_per_m = v.engine.beta_per_m;
  p.nu_D = v.engine.nu_D;
  p.vane_design_max_rad = v.vanes.deflection_max_rad;
  p.engine_tau_s = v.engine.time_constant_s * disp.engine_tau_scale;
  p.vane_tau_s = v.vanes.time_constant_s * disp.vane_tau_scale;
  p.thrust_efficiency = disp.thrust_efficiency;
  p.vane_rate_radps = v.vanes.rate_max_radps;
  p.roll_gain_m = v.vanes.roll_gain_m;
  p.pad_altitude_m = env.atmosphere.pad_altitude_m;
  p.temperature_offset_K = env.atmosphere.temperature_offset_K;
  return p;
}

Vec3 ThrustDirectionBody(double vane_pitch_rad, double vane_yaw_rad) {
  // R_y(dp) R_z(dy) [1 0 0]: the jet (and so the thrust) turned by +dp about y_B and +dy about z_B.
  const double cp = std::cos(vane_pitch_rad), sp = std::sin(vane_pitch_rad);
  const double cy = std::cos(vane_yaw_rad), sy = std::sin(vane_yaw_rad);
  return Vec3(cp * cy, sy, -sp * cy);
}

void Derivatives(const double* x, const ModelInput& in, const ModelParams& p, double* xdot,
                 ModelForces* forces) {
  Kinetics k;
  ComputeForces(x, in, p, k);
  const ModelForces& f = k.f;

  // Eq. (1): fuel flow from the engine's gross thrust (vane and efficiency losses burn fuel too).
  xdot[kMass] = in.fuel_empty ? 0.0 : -p.alpha_s_per_m * std::fabs(x[kThrustGross]);

  if (in.on_ground) {
    for (int i = kPos; i < kThrustGross; ++i) xdot[i] = 0.0;
  } else {
    // Eq. (2): r_dot = v, v_dot = F_I / m + g (g along -Up).
    for (int i = 0; i < 3; ++i) xdot[kPos + i] = x[kVel + i];
    xdot[kVel] = f.specific_force_I_mps2[0] - p.gravity_mps2;
    xdot[kVel + 1] = f.specific_force_I_mps2[1];
    xdot[kVel + 2] = f.specific_force_I_mps2[2];
    // Eq. (6a): q_dot = 0.5 Omega(w) q.
    const double q0 = x[kQuat], q1 = x[kQuat + 1], q2 = x[kQuat + 2], q3 = x[kQuat + 3];
    const double wx = x[kRate], wy = x[kRate + 1], wz = x[kRate + 2];
    xdot[kQuat] = 0.5 * (-wx * q1 - wy * q2 - wz * q3);
    xdot[kQuat + 1] = 0.5 * (wx * q0 + wz * q2 - wy * q3);
    xdot[kQuat + 2] = 0.5 * (wy * q0 - wz * q1 + wx * q3);
    xdot[kQuat + 3] = 0.5 * (wz * q0 + wy * q1 - wx * q2);
    // Eq. (6b)/(7): J w_dot = M - w x J w (principal axes).
    const Vec3& J = p.inertia_kgm2;
    const Vec3 w(wx, wy, wz);
    const Vec3 Jw = J.cwiseProduct(w);
    const Vec3 wdot = (f.moment_B_Nm - w.cross(Jw)).cwiseQuotient(J);
    for (int i = 0; i < 3; ++i) xdot[kRate + i] = wdot[i];
  }

  // Engine (eq. 17): lag + rate limit towards the target clamped to [T_min, T_max(h)] (eq. 18).
  double target = 0.0;
  switch (in.thrust_target) {
    case ThrustTarget::kHold:
      target = x[kThrustGross];
      break;
    case ThrustTarget::kIdle:
      target = in.thrust_min_N;
      break;
    case ThrustTarget::kCommand:
      target = Clamp(in.thrust_cmd_gross_N, in.thrust_min_N,
                     std::max(f.thrust_max_at_h_N, in.thrust_min_N));
      break;
    case ThrustTarget::kZero:
      target = 0.0;
      break;
  }
  xdot[kThrustGross] = LagRate(x[kThrustGross], target, p.engine_tau_s, in.thrust_rate_max_Nps);
  // Vane servos: lag + rate limit towards the command clamped to the available limit.
  for (int i = 0; i < 3; ++i) {
    const double cmd = Clamp(in.vane_cmd_rad[i], -in.vane_max_rad, in.vane_max_rad);
    xdot[kVanePitch + i] = LagRate(x[kVanePitch + i], cmd, p.vane_tau_s, p.vane_rate_radps);
  }
  if (forces != nullptr) *forces = f;
}

double LiftoffMargin(const double* x, const ModelInput& in, const ModelParams& p) {
  Kinetics k;
  ComputeForces(x, in, p, k);
  return k.f.specific_force_I_mps2[0] * x[kMass] - x[kMass] * p.gravity_mps2;
}

}  // namespace fsvf::vsim
