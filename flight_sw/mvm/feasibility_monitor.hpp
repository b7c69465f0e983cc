#pragma once
// Feasibility monitor: tells, from the engine status of the sensor frame (its thrust range), the
// mass estimate and the height, when the mission cannot be flown any more, in any mode
// (docs/flight_sw.md, "Declared infeasibility"). Pure: explicit inputs, no clocks, no allocation.
//   thrust_below_weight      T_max < (1 + hover_margin) m g: cannot hover, brake or land softly
//   min_thrust_above_weight  T_min > m g / (1 + descent_margin): cannot stop climbing or descend
//   fuel_short               in flight, fuel left < fuel_reserve_factor x the fuel of a vertical
//                            landing from here (VerticalLandingFuel_kg): declared while that landing
//                            can still be flown, never after the tank ran dry
//   cannot_brake             in a descent after a reported thrust loss, full thrust from now (the
//                            design engine's lag and spool rate, BrakingDrop_m) cannot slow the
//                            descent to the soft speed before the ground: no soft landing exists
// A condition must hold for confirm_s (mass noise) before it is declared; it is declared once.
#include <cstdint>

#include "common/params/vehicle_params.hpp"
#include "common/time/time.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::mvm {

/// Why the flight software declared the mission infeasible (summary.json `declared_infeasibility`).
enum class Declared : std::uint8_t {
  kNone,
  kThrustBelowWeight,
  kMinThrustAboveWeight,
  kFuelShort,
  kUnreachable,
  kCannotBrake,
};
/// "none", "thrust_below_weight", "min_thrust_above_weight", "fuel_short", "unreachable",
/// "cannot_brake".
[[nodiscard]] const char* DeclaredName(Declared d);

/// What the vertical landing of a fuel_short declaration costs: the design model's fuel law
/// (mdot = alpha T, eq. 1) and the descent rates landing guidance flies after a declaration.
struct LandingFuelModel {
  double mass_dry_kg = 0.0;
  double alpha_s_per_m = 0.0;        ///< fuel per thrust impulse [kg/(N s)]
  double thrust_min_N = 0.0;         ///< idle: a climb is stopped coasting at idle thrust
  double gravity_mps2 = 9.80665;
  double fast_descent_rate_mps = 2.0;  ///< landing.emergency_descent_rate_mps, above slow_below_m
  double slow_below_m = 4.0;           ///< landing.start_altitude_m
  double slow_descent_rate_mps = 0.5;  ///< landing.descent_rate_mps, below slow_below_m
};
[[nodiscard]] LandingFuelModel LandingFuelModelOf(const VehicleParams& design_model,
                                                  const fsw::FlightSwParams& params);

/// Fuel [kg] of a vertical landing at hover thrust (m g) from `height_m` above the ground, climbing
/// at `v_up_mps`: a climb first coasts up at idle (h + v^2 / (2 (g - T_min / m))), then the descent
/// at fast_descent_rate_mps down to slow_below_m and at slow_descent_rate_mps below it. Without
/// margin (the monitor multiplies by fuel_reserve_factor). Heights below 0 count as 0.
[[nodiscard]] double VerticalLandingFuel_kg(const LandingFuelModel& m, double mass_kg,
                                            double height_m, double v_up_mps);

/// Vertical braking at full thrust with the design engine (first-order lag, spool-rate limit).
struct BrakingModel {
  double gravity_mps2 = 9.80665;
  double engine_tau_s = 0.35;          ///< design engine time constant
  double thrust_rate_max_Nps = 1e9;    ///< design spool-rate limit
};
[[nodiscard]] BrakingModel BrakingModelOf(const VehicleParams& design_model, double gravity_mps2);

/// Height [m] the vehicle loses from now until its descent speed is down to `v_end_mps` (> 0) when
/// the engine is commanded to `thrust_max_N` at once, starting from the measured `thrust_now_N`
/// (the lag and the rate limit of the model; upright, no drag, constant mass: the mass falls and the
/// drag brakes, so the figure is slightly long). 0 when already slower; +infinity when the thrust
/// never exceeds the weight or the speed is not reached within 120 s. Fixed 5 ms steps (the lag is
/// integrated exactly over a step, the kinematics by the trapezoid rule), at most 24,000 of them.
[[nodiscard]] double BrakingDrop_m(const BrakingModel& m, double mass_kg, double v_up_mps,
                                   double thrust_now_N, double thrust_max_N, double v_end_mps);

/// BrakingDrop_m without lag or rate limit at a constant thrust_N (the plan model's braking):
/// (v^2 - v_end^2) / 2a, a = thrust_N / m - g; the same 0 / +infinity cases (the 120 s cap included).
[[nodiscard]] double IdealBrakingDrop_m(double gravity_mps2, double mass_kg, double v_up_mps,
                                        double thrust_N, double v_end_mps);

struct MonitorInput {
  TimeNs t_ns = 0;
  bool engine_running = false;  ///< the frame's engine state is kRunning (its ranges are valid)
  gnc::EngineLimits limits;     ///< the frame's available ranges
  double mass_kg = 0.0;         ///< mass estimate
  bool in_flight = false;       ///< takeoff, optimal or landing guidance (fuel_short is judged only then)
  double height_m = 0.0;        ///< above the ground under the vehicle (the landing pad's altitude)
  double v_up_mps = 0.0;        ///< vertical velocity estimate (up positive)
  /// cannot_brake is judged only when true: descending under guidance (optimal guidance's descent
  /// or landing guidance) with a thrust loss reported (limits below the design thrust range).
  bool braking_judged = false;
  double thrust_now_N = 0.0;    ///< measured thrust (<= 0: unknown, taken as the weight)
  BrakingModel braking{};       ///< the engine's braking response now (spool rate of the derated engine)
};

class FeasibilityMonitor {
 public:
  /// Thrust checks only (no fuel model: fuel_short is never raised).
  FeasibilityMonitor(const fsw::MonitorParams& params, double gravity_mps2)
      : params_(params), g_mps2_(gravity_mps2) {}
  /// Thrust and fuel checks with the given fuel model (tests: hand-computed edges).
  FeasibilityMonitor(const fsw::MonitorParams& params, double gravity_mps2,
                     const LandingFuelModel& fuel)
      : params_(params), g_mps2_(gravity_mps2), fuel_(fuel), has_fuel_model_(true) {}
  /// Thrust and fuel checks, the fuel model from the design model and the landing parameters (what
  /// the flight software uses).
  FeasibilityMonitor(const VehicleParams& design_model, const fsw::FlightSwParams& params)
      : FeasibilityMonitor(params.monitor, params.control.gravity_mps2,
                           LandingFuelModelOf(design_model, params)) {
    soft_speed_mps_ = params.landing.descent_rate_mps + params.monitor.cannot_brake_speed_tol_mps;
  }

  /// One period; returns the reason on the period it is first confirmed, kNone otherwise.
  [[nodiscard]] Declared Update(const MonitorInput& in);

  /// Pure checks of one frame (no persistence).
  [[nodiscard]] bool ThrustBelowWeight(const gnc::EngineLimits& l, double mass_kg) const;
  [[nodiscard]] bool MinThrustAboveWeight(const gnc::EngineLimits& l, double mass_kg) const;
  /// Fuel left (mass estimate - dry mass) below fuel_reserve_factor x VerticalLandingFuel_kg.
  [[nodiscard]] bool FuelShort(const MonitorInput& in) const;
  /// fuel_reserve_factor x VerticalLandingFuel_kg for this frame (0 without a fuel model).
  [[nodiscard]] double Reserve_kg(const MonitorInput& in) const;
  /// braking_judged, descending, and BrakingDrop_m to the soft speed (landing.descent_rate_mps +
  /// monitor.cannot_brake_speed_tol_mps), with in.braking, longer than the height above the pad.
  [[nodiscard]] bool CannotBrake(const MonitorInput& in) const;
  /// The soft speed (tests set it; the flight software's comes from its params).
  void SetSoftSpeed(double soft_speed_mps) { soft_speed_mps_ = soft_speed_mps; }

 private:
  fsw::MonitorParams params_;
  double g_mps2_;
  LandingFuelModel fuel_{};
  bool has_fuel_model_ = false;
  double soft_speed_mps_ = 0.6;
  bool below_ = false, above_ = false, fuel_short_ = false, cannot_brake_ = false;
  TimeNs below_since_ns_ = 0, above_since_ns_ = 0, fuel_short_since_ns_ = 0, cannot_brake_since_ns_ = 0;
  bool declared_ = false;
};

}  // namespace fsvf::mvm
