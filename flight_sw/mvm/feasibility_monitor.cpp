#include "flight_sw/mvm/feasibility_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace fsvf::mvm {

const char* DeclaredName(Declared d) {
  switch (d) {
    case Declared::kNone: return "none";
    case Declared::kThrustBelowWeight: return "thrust_below_weight";
    case Declared::kMinThrustAboveWeight: return "min_thrust_above_weight";
    case Declared::kFuelShort: return "fuel_short";
    case Declared::kUnreachable: return "unreachable";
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

Declared FeasibilityMonitor::Update(const MonitorInput& in) {
  // No range reported (engine off, starting) or no mass: nothing to judge.
  const bool valid = in.engine_running && in.mass_kg > 0.0 && in.limits.thrust_max_N > 0.0 &&
                     in.limits.thrust_max_N >= in.limits.thrust_min_N;
  const bool below = valid && ThrustBelowWeight(in.limits, in.mass_kg);
  const bool above = valid && MinThrustAboveWeight(in.limits, in.mass_kg);
  const bool fuel_short = in.engine_running && FuelShort(in);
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
  // After the thrust checks: with thrust below weight no vertical landing is soft anyway.
  if (fuel_short_ && in.t_ns - fuel_short_since_ns_ >= confirm_ns) {
    declared_ = true;
    return Declared::kFuelShort;
  }
  return Declared::kNone;
}

}  // namespace fsvf::mvm
