#include "flight_sw/mvm/feasibility_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fsvf::mvm {

const char* DeclaredName(Declared d) {
  switch (d) {
    case Declared::kNone: return "none";
    case Declared::kThrustBelowWeight: return "thrust_below_weight";
    case Declared::kMinThrustAboveWeight: return "min_thrust_above_weight";
    case Declared::kFuelShort: return "fuel_short";
    case Declared::kUnreachable: return "unreachable";
    case Declared::kCannotBrake: return "cannot_brake";
  }
  return "?";
}

LandingFuelModel LandingFuelModelOf(const VehicleParams& design_model,
                                    const fsw::FlightSwParams& params) {
  LandingFuelModel m;
  m.mass_dry_kg = design_model.mass.mass_dry_kg;
  m.alpha_s_per_m = design_model.engine.alpha_s_per_m;
  m.thrust_min_N = design_model.engine.thrust_min_N;
  m.gravity_mps2 = params.control.gravity_mps2;
  m.fast_descent_rate_mps = params.landing.emergency_descent_rate_mps;
  m.slow_below_m = params.landing.start_altitude_m;
  m.slow_descent_rate_mps = params.landing.descent_rate_mps;
  return m;
}

BrakingModel BrakingModelOf(const VehicleParams& design_model, double gravity_mps2) {
  BrakingModel m;
  m.gravity_mps2 = gravity_mps2;
  m.engine_tau_s = design_model.engine.time_constant_s;
  m.thrust_rate_max_Nps =
      design_model.engine.thrust_rate_max_Nps > 0.0 ? design_model.engine.thrust_rate_max_Nps : 1e9;
  return m;
}

double BrakingDrop_m(const BrakingModel& m, double mass_kg, double v_up_mps, double thrust_now_N,
                     double thrust_max_N, double v_end_mps) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(mass_kg > 0.0) || !(v_end_mps > 0.0)) return kInf;
  if (v_up_mps >= -v_end_mps) return 0.0;  // already slow enough (or climbing)
  const double weight_N = mass_kg * m.gravity_mps2;
  if (!(thrust_max_N > weight_N)) return kInf;
  constexpr double kDt_s = 0.005;
  constexpr int kMaxSteps = 24000;  // 120 s
  // Over a step the lag moves T towards T_max by (1 - e^{-dt/tau}) of the gap, at most rate x dt.
  const double lag = m.engine_tau_s > 0.0 ? 1.0 - std::exp(-kDt_s / m.engine_tau_s) : 1.0;
  const double dT_max = m.thrust_rate_max_Nps * kDt_s;
  double thrust_N = thrust_now_N > 0.0 ? thrust_now_N : weight_N;
  double v = v_up_mps;
  double drop_m = 0.0;
  for (int i = 0; i < kMaxSteps; ++i) {
    const double a0 = thrust_N / mass_kg - m.gravity_mps2;
    thrust_N += std::clamp((thrust_max_N - thrust_N) * lag, -dT_max, dT_max);
    const double a1 = thrust_N / mass_kg - m.gravity_mps2;
    const double v1 = v + 0.5 * (a0 + a1) * kDt_s;
    if (v1 >= -v_end_mps) {
      // Within the step: the speed reached -v_end; the drop up to it at the mean speed of that part.
      const double f = (-v_end_mps - v) / (v1 - v);
      return drop_m - f * kDt_s * 0.5 * (v + (-v_end_mps));
    }
    drop_m -= 0.5 * (v + v1) * kDt_s;
    v = v1;
  }
  return kInf;
}

double IdealBrakingDrop_m(double gravity_mps2, double mass_kg, double v_up_mps, double thrust_N,
                          double v_end_mps) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(mass_kg > 0.0) || !(v_end_mps > 0.0)) return kInf;
  if (v_up_mps >= -v_end_mps) return 0.0;
  const double a = thrust_N / mass_kg - gravity_mps2;
  if (!(a > 0.0)) return kInf;
  if ((-v_up_mps - v_end_mps) / a > 120.0) return kInf;  // as BrakingDrop_m's step cap
  return (v_up_mps * v_up_mps - v_end_mps * v_end_mps) / (2.0 * a);
}

double VerticalLandingFuel_kg(const LandingFuelModel& m, double mass_kg, double height_m,
                              double v_up_mps) {
  double h_m = std::max(height_m, 0.0);
  // A climb is stopped at idle thrust: the vehicle coasts up by v^2 / (2 a), a = g - T_min / m.
  const double decel_mps2 = m.gravity_mps2 - m.thrust_min_N / mass_kg;
  if (v_up_mps > 0.0 && decel_mps2 > 0.0) h_m += v_up_mps * v_up_mps / (2.0 * decel_mps2);
  const double slow_m = std::min(h_m, m.slow_below_m);
  const double descent_s = (h_m - slow_m) / std::max(m.fast_descent_rate_mps, 1e-3) +
                           slow_m / std::max(m.slow_descent_rate_mps, 1e-3);
  // A steady descent needs the weight in thrust (hover), mdot = alpha m g.
  return m.alpha_s_per_m * mass_kg * m.gravity_mps2 * descent_s;
}

bool FeasibilityMonitor::ThrustBelowWeight(const gnc::EngineLimits& l, double mass_kg) const {
  return l.thrust_max_N < (1.0 + params_.hover_margin) * mass_kg * g_mps2_;
}

bool FeasibilityMonitor::MinThrustAboveWeight(const gnc::EngineLimits& l, double mass_kg) const {
  return l.thrust_min_N * (1.0 + params_.descent_margin) > mass_kg * g_mps2_;
}

double FeasibilityMonitor::Reserve_kg(const MonitorInput& in) const {
  if (!has_fuel_model_) return 0.0;
  return params_.fuel_reserve_factor *
         VerticalLandingFuel_kg(fuel_, in.mass_kg, in.height_m, in.v_up_mps);
}

bool FeasibilityMonitor::FuelShort(const MonitorInput& in) const {
  if (!has_fuel_model_ || !in.in_flight || !(in.mass_kg > 0.0)) return false;
  return in.mass_kg - fuel_.mass_dry_kg < Reserve_kg(in);
}

bool FeasibilityMonitor::CannotBrake(const MonitorInput& in) const {
  if (!in.braking_judged || !in.engine_running || !(in.mass_kg > 0.0)) return false;
  if (!(in.v_up_mps < 0.0) || !(in.limits.thrust_max_N > 0.0)) return false;
  return BrakingDrop_m(in.braking, in.mass_kg, in.v_up_mps, in.thrust_now_N, in.limits.thrust_max_N,
                       soft_speed_mps_) > std::max(in.height_m, 0.0);
}

Declared FeasibilityMonitor::Update(const MonitorInput& in) {
  // No range reported (engine off, starting) or no mass: nothing to judge.
  const bool valid = in.engine_running && in.mass_kg > 0.0 && in.limits.thrust_max_N > 0.0 &&
                     in.limits.thrust_max_N >= in.limits.thrust_min_N;
  const bool below = valid && ThrustBelowWeight(in.limits, in.mass_kg);
  const bool above = valid && MinThrustAboveWeight(in.limits, in.mass_kg);
  const bool fuel_short = in.engine_running && FuelShort(in);
  const bool cannot_brake = valid && !below && CannotBrake(in);
  if (cannot_brake && !cannot_brake_) cannot_brake_since_ns_ = in.t_ns;
  cannot_brake_ = cannot_brake;
  if (below && !below_) below_since_ns_ = in.t_ns;
  if (above && !above_) above_since_ns_ = in.t_ns;
  if (fuel_short && !fuel_short_) fuel_short_since_ns_ = in.t_ns;
  below_ = below;
  above_ = above;
  fuel_short_ = fuel_short;
  if (declared_) return Declared::kNone;
  const TimeNs confirm_ns = SecondsToNs(params_.confirm_s);
  if (above_ && in.t_ns - above_since_ns_ >= confirm_ns) {
    declared_ = true;
    return Declared::kMinThrustAboveWeight;
  }
  if (below_ && in.t_ns - below_since_ns_ >= confirm_ns) {
    declared_ = true;
    return Declared::kThrustBelowWeight;
  }
  // Braking is urgent: its own (short) confirmation, before fuel (no vertical landing is soft then).
  if (cannot_brake_ &&
      in.t_ns - cannot_brake_since_ns_ >= SecondsToNs(params_.cannot_brake_confirm_s)) {
    declared_ = true;
    return Declared::kCannotBrake;
  }
  // After the thrust checks: with thrust below weight no vertical landing is soft anyway.
  if (fuel_short_ && in.t_ns - fuel_short_since_ns_ >= confirm_ns) {
    declared_ = true;
    return Declared::kFuelShort;
  }
  return Declared::kNone;
}

}  // namespace fsvf::mvm
