#pragma once
// The truth-side braking certificate (issue 13): after a propulsion fault, could ANY flight software
// still have landed softly? Pure function of the truth state just after the fault, the model input in
// effect after it and the model parameters; no simulator object (docs/vehicle_sim.md, "Braking bound").
//
// It integrates the truth dynamics (Derivatives) under the IDEAL braking response:
//   - the engine asked for its full available gross thrust at once (ThrustTarget::kCommand,
//     thrust_cmd_gross_N = thrust_max_N; clamped to T_max(h) by the model). The engine's own lag and
//     spool-rate limit stay: they are physics. Full thrust all the way down maximises the upward force
//     at every instant, hence minimises the speed at the ground (v^2(0) = v0^2 + 2 int (g - a_T) dh);
//   - vanes at zero (no vane drag loss: the most thrust the engine can give);
//   - body upright (q_BI identity: x_B up), rates zero: all thrust vertical;
//   - no detection delay: the response starts at the fault time;
//   - the wind at the fault time held.
// Each idealisation is on the optimistic side, so `min_touchdown_speed_mps` is a LOWER BOUND on the
// touchdown speed any flight software could get (up to the drag's attitude dependence, which is small
// at these speeds: docs). A flight that does better than the bound is impossible; one that lands
// within a margin of it did about as well as physics allowed.
#include <optional>

#include "vehicle_sim/vehicle_model.hpp"

namespace fsvf::vsim {

struct BrakingBoundParams {
  double soft_speed_mps = 0.6;   ///< "braked": descent speed within this (criteria touchdown_vz + tol)
  double step_s = 1e-3;          ///< RK4 step (docs: error vs 0.25 ms below 1e-9 m/s)
  double time_cap_s = 300.0;     ///< stop integrating after this long (neither event: `capped`)
};

struct BrakingBound {
  double t_fault_s = 0.0;
  double height_m = 0.0;           ///< CoM height above the ground at the fault
  double v_up_mps = 0.0;           ///< vertical speed at the fault (negative descending)
  double mass_kg = 0.0;
  double thrust_N = 0.0;           ///< produced thrust at the fault (efficiency, vane loss)
  double thrust_max_N = 0.0;       ///< produced thrust available: efficiency x T_max(h) at the fault height
  double weight_N = 0.0;           ///< m g at the fault
  double soft_speed_mps = 0.6;     ///< the parameter used
  /// Ground contact speed (positive down) under ideal braking; nullopt: it still brakes to the soft speed.
  std::optional<double> min_touchdown_speed_mps;
  /// Where the ideal response reaches the soft speed (nullopt: it hits the ground first).
  std::optional<double> soft_at_height_m;
  double t_end_s = 0.0;            ///< time after the fault at which the integration stopped
  int steps = 0;                   ///< RK4 steps taken (cost)
  bool capped = false;             ///< neither event within the time cap: no certificate (both nullopt)
};

/// The certificate from the truth state `x` just after the fault, the input `in` in effect after it
/// and the model `p`. "Braked" means v_up >= -soft_speed with an upward (or zero) acceleration under
/// full thrust: from there thrust can hold the descent soft. A climb with the thrust to stop falling
/// is "braked" at once; a climb without it (T_max(h) < weight) is integrated over its apex down to the
/// ground. Contact: CoM height 0 (the simulator's touchdown). The event inside the last step is located
/// by bisection of the step length (RK4 re-run from the step's start), so the result does not depend
/// on where the grid falls.
[[nodiscard]] BrakingBound ComputeBrakingBound(double t_fault_s, const StateVector& x, const ModelInput& in,
                                               const ModelParams& p, const BrakingBoundParams& bp = {});

}  // namespace fsvf::vsim
