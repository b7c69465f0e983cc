#pragma once
// Feasibility monitor: tells, from the engine status of the sensor frame (its thrust range), the
// mass estimate and the height, when the mission cannot be flown any more, in any mode
// (docs/flight_sw.md, "Declared infeasibility"). Pure: explicit inputs, no clocks, no allocation.
//   thrust_below_weight      T_max < (1 + hover_margin) m g: cannot hover, brake or land softly
//   min_thrust_above_weight  T_min > m g / (1 + descent_margin): cannot stop climbing or descend
//   fuel_short               in flight, fuel left < fuel_reserve_factor x the fuel of a vertical
//                            landing from here (VerticalLandingFuel_kg): declared while that landing
//                            can still be flown, never after the tank ran dry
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
};
/// "none", "thrust_below_weight", "min_thrust_above_weight", "fuel_short", "unreachable".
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

struct MonitorInput {
  TimeNs t_ns = 0;
  bool engine_running = false;  ///< the frame's engine state is kRunning (its ranges are valid)
  gnc::EngineLimits limits;     ///< the frame's available ranges
  double mass_kg = 0.0;         ///< mass estimate
  bool in_flight = false;       ///< takeoff, optimal or landing guidance (fuel_short is judged only then)
  double height_m = 0.0;        ///< above the ground under the vehicle (the landing pad's altitude)
  double v_up_mps = 0.0;        ///< vertical velocity estimate (up positive)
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
                           LandingFuelModelOf(design_model, params)) {}

  /// One period; returns the reason on the period it is first confirmed, kNone otherwise.
  [[nodiscard]] Declared Update(const MonitorInput& in);

  /// Pure checks of one frame (no persistence).
  [[nodiscard]] bool ThrustBelowWeight(const gnc::EngineLimits& l, double mass_kg) const;
  [[nodiscard]] bool MinThrustAboveWeight(const gnc::EngineLimits& l, double mass_kg) const;
  /// Fuel left (mass estimate - dry mass) below fuel_reserve_factor x VerticalLandingFuel_kg.
  [[nodiscard]] bool FuelShort(const MonitorInput& in) const;
  /// fuel_reserve_factor x VerticalLandingFuel_kg for this frame (0 without a fuel model).
  [[nodiscard]] double Reserve_kg(const MonitorInput& in) const;

 private:
  fsw::MonitorParams params_;
  double g_mps2_;
  LandingFuelModel fuel_{};
  bool has_fuel_model_ = false;
  bool below_ = false, above_ = false, fuel_short_ = false;
  TimeNs below_since_ns_ = 0, above_since_ns_ = 0, fuel_short_since_ns_ = 0;
  bool declared_ = false;
};

}  // namespace fsvf::mvm
