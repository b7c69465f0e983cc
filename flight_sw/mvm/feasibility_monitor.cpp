#include "flight_sw/mvm/feasibility_monitor.hpp"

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

bool FeasibilityMonitor::ThrustBelowWeight(const gnc::EngineLimits& l, double mass_kg) const {
  return l.thrust_max_N < (1.0 + params_.hover_margin) * mass_kg * g_mps2_;
}

bool FeasibilityMonitor::MinThrustAboveWeight(const gnc::EngineLimits& l, double mass_kg) const {
  return l.thrust_min_N * (1.0 + params_.descent_margin) > mass_kg * g_mps2_;
}

Declared FeasibilityMonitor::Update(const MonitorInput& in) {
  // No range reported (engine off, starting) or no mass: nothing to judge.
  const bool valid = in.engine_running && in.mass_kg > 0.0 && in.limits.thrust_max_N > 0.0 &&
                     in.limits.thrust_max_N >= in.limits.thrust_min_N;
  const bool below = valid && ThrustBelowWeight(in.limits, in.mass_kg);
  const bool above = valid && MinThrustAboveWeight(in.limits, in.mass_kg);
  if (below && !below_) below_since_ns_ = in.t_ns;
  if (above && !above_) above_since_ns_ = in.t_ns;
  below_ = below;
  above_ = above;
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
  return Declared::kNone;
}

}  // namespace fsvf::mvm
