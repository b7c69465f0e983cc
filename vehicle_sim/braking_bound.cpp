#include "vehicle_sim/braking_bound.hpp"

#include <algorithm>

namespace fsvf::vsim {
namespace {

// The ideal response's right-hand side: the truth model with the attitude held upright (an ideal
// attitude controller: the aero moment of a side wind would otherwise tilt the body in the bound).
void Rhs(const StateVector& x, const ModelInput& in, const ModelParams& p, StateVector& xdot) {
  Derivatives(x.data(), in, p, xdot.data());
  for (int i = kQuat; i < kRate + 3; ++i) xdot[i] = 0.0;
}

StateVector Rk4Step(const StateVector& x, const ModelInput& in, const ModelParams& p, double h) {
  StateVector k1, k2, k3, k4, tmp;
  Rhs(x, in, p, k1);
  for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
  Rhs(tmp, in, p, k2);
  for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
  Rhs(tmp, in, p, k3);
  for (int i = 0; i < kNumStates; ++i) tmp[i] = x[i] + h * k3[i];
  Rhs(tmp, in, p, k4);
  StateVector out;
  for (int i = 0; i < kNumStates; ++i) out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return out;
}

enum class Event { kNone, kSoft, kContact };

Event Classify(const StateVector& x, const ModelInput& in, const ModelParams& p, double soft_mps) {
  StateVector xdot;
  Rhs(x, in, p, xdot);
  // Soft first: a state at the ground within the soft speed is a soft touchdown.
  if (x[kVel] >= -soft_mps && xdot[kVel] >= 0.0) return Event::kSoft;
  if (x[kPos] <= 0.0) return Event::kContact;
  return Event::kNone;
}

}  // namespace

BrakingBound ComputeBrakingBound(double t_fault_s, const StateVector& x_fault, const ModelInput& in_fault,
                                 const ModelParams& p, const BrakingBoundParams& bp) {
  BrakingBound b;
  b.t_fault_s = t_fault_s;
  b.height_m = x_fault[kPos];
  b.v_up_mps = x_fault[kVel];
  b.mass_kg = x_fault[kMass];
  b.weight_N = x_fault[kMass] * p.gravity_mps2;
  b.soft_speed_mps = bp.soft_speed_mps;
  ModelForces f;
  StateVector scratch;
  Derivatives(x_fault.data(), in_fault, p, scratch.data(), &f);
  b.thrust_N = f.thrust_N;
  b.thrust_max_N = p.thrust_efficiency * in_fault.efficiency * f.thrust_max_at_h_N;

  // The ideal response: upright, rates and vanes zero, full available thrust asked for at once (a
  // running engine only: a failed or shut-down one cannot be commanded, that is physics too).
  StateVector x = x_fault;
  x[kQuat] = 1.0;
  x[kQuat + 1] = x[kQuat + 2] = x[kQuat + 3] = 0.0;
  for (int i = 0; i < 3; ++i) x[kRate + i] = x[kVanePitch + i] = 0.0;
  ModelInput in = in_fault;
  if (in.thrust_target == ThrustTarget::kCommand) in.thrust_cmd_gross_N = in.thrust_max_N;
  for (double& v : in.vane_cmd_rad) v = 0.0;
  in.on_ground = false;

  auto finish = [&](const StateVector& xe, Event e, double t) {
    b.t_end_s = t;
    if (e == Event::kContact) {
      b.min_touchdown_speed_mps = -xe[kVel];
    } else {
      b.soft_at_height_m = std::max(xe[kPos], 0.0);
    }
    return b;
  };
  Event e0 = Classify(x, in, p, bp.soft_speed_mps);
  if (e0 != Event::kNone) return finish(x, e0, 0.0);

  const int n_max = static_cast<int>(bp.time_cap_s / bp.step_s);
  for (int k = 0; k < n_max; ++k) {
    if (x[kMass] <= p.mass_dry_kg) {  // flame-out, as the simulator's engine logic
      in.fuel_empty = true;
      in.thrust_target = ThrustTarget::kZero;
    }
    const StateVector x1 = Rk4Step(x, in, p, bp.step_s);
    ++b.steps;
    const Event e1 = Classify(x1, in, p, bp.soft_speed_mps);
    if (e1 == Event::kNone) {
      x = x1;
      continue;
    }
    // The first event inside the step: bisect the step length (RK4 from the step's start).
    double lo = 0.0, hi = bp.step_s;
    StateVector x_hi = x1;
    Event e_hi = e1;
    for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      const StateVector xm = Rk4Step(x, in, p, mid);
      const Event em = Classify(xm, in, p, bp.soft_speed_mps);
      if (em == Event::kNone) {
        lo = mid;
      } else {
        hi = mid;
        x_hi = xm;
        e_hi = em;
      }
    }
    return finish(x_hi, e_hi, k * bp.step_s + hi);
  }
  b.t_end_s = n_max * bp.step_s;
  b.capped = true;  // neither event within the cap: no certificate either way
  return b;
}

}  // namespace fsvf::vsim
