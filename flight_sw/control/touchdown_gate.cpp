#include "flight_sw/control/touchdown_gate.hpp"

#include <cmath>

namespace fsvf::control {

namespace {
// NaN compares false: written so that a non-finite input is "disturbed" and never "steady".
bool Above(double x, double threshold) { return !(x <= threshold); }
bool Below(double x, double threshold) { return x < threshold; }
}  // namespace

bool TouchdownGateDisturbed(const TouchdownGateParams& p, const TouchdownGateInput& in) {
  return Above(in.tilt_rad, p.tilt_close_rad) || Above(in.rate_radps, p.rate_close_radps) ||
         Above(in.offset_m, p.offset_close_m) || Above(in.speed_mps, p.speed_close_mps);
}

bool TouchdownGateSteady(const TouchdownGateParams& p, const TouchdownGateInput& in) {
  return Below(in.tilt_rad, p.tilt_open_rad) && Below(in.rate_radps, p.rate_open_radps) &&
         Below(in.offset_m, p.offset_open_m) && Below(in.speed_mps, p.speed_open_mps);
}

TouchdownGateState UpdateTouchdownGate(const TouchdownGateParams& p, const TouchdownGateState& state,
                                       const TouchdownGateInput& in, double dt_s) {
  if (!p.enabled || !in.height_above_pad_m) return TouchdownGateState{};
  TouchdownGateState s = state;
  // A height that is not a number, or the hold time used up: the descent is not gated; the
  // hold-time account stays with the landing.
  if (!std::isfinite(*in.height_above_pad_m) || s.exhausted) {
    s.holding = false;
    s.steady_s = 0.0;
    return s;
  }
  if (!s.holding) {
    // A hold starts only within the gate; once begun it goes on above height_m (a hover at v = 0
    // drifts across it: ending the hold there chattered hold/resume every 10-30 ms, RTG-fault-single-0105).
    if (*in.height_above_pad_m < p.height_m && *in.height_above_pad_m >= p.commit_height_m &&
        in.ref_speed_mps < p.speed_open_mps && TouchdownGateDisturbed(p, in)) {
      s.holding = true;
      s.steady_s = 0.0;
      ++s.holds;
    }
    return s;
  }
  s.held_total_s += dt_s;
  s.steady_s = TouchdownGateSteady(p, in) ? s.steady_s + dt_s : 0.0;
  // Small tolerance: a sum of periods may land a hair under the bound.
  const double eps_s = 1e-9;
  if (s.held_total_s + eps_s >= p.hold_max_s) {
    s.holding = false;
    s.exhausted = true;
    s.steady_s = 0.0;
  } else if (s.steady_s + eps_s >= p.recover_s) {
    s.holding = false;
    s.steady_s = 0.0;
  }
  return s;
}

double TouchdownGateHoldVerticalSpeed(const TouchdownGateParams& p, double height_above_pad_m) {
  return height_above_pad_m < p.climb_below_m ? p.climb_rate_mps : 0.0;
}

}  // namespace fsvf::control
