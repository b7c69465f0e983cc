#pragma once
// Feasibility monitor: tells, from the engine status of the sensor frame (its thrust range) and the
// mass estimate, when the mission cannot be flown any more, in any mode (docs/flight_sw.md,
// "Declared infeasibility"). Pure: explicit inputs, no clocks, no allocation.
//   thrust_below_weight      T_max < (1 + hover_margin) m g: cannot hover, brake or land softly
//   min_thrust_above_weight  T_min > m g / (1 + descent_margin): cannot stop climbing or descend
// A condition must hold for confirm_s (mass noise) before it is declared; it is declared once.
#include <cstdint>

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

struct MonitorInput {
  TimeNs t_ns = 0;
  bool engine_running = false;  ///< the frame's engine state is kRunning (its ranges are valid)
  gnc::EngineLimits limits;     ///< the frame's available ranges
  double mass_kg = 0.0;         ///< mass estimate
};

class FeasibilityMonitor {
 public:
  FeasibilityMonitor(const fsw::MonitorParams& params, double gravity_mps2)
      : params_(params), g_mps2_(gravity_mps2) {}

  /// One period; returns the reason on the period it is first confirmed, kNone otherwise.
  [[nodiscard]] Declared Update(const MonitorInput& in);

  /// Pure checks of one frame (no persistence).
  [[nodiscard]] bool ThrustBelowWeight(const gnc::EngineLimits& l, double mass_kg) const;
  [[nodiscard]] bool MinThrustAboveWeight(const gnc::EngineLimits& l, double mass_kg) const;

 private:
  fsw::MonitorParams params_;
  double g_mps2_;
  bool below_ = false, above_ = false;
  TimeNs below_since_ns_ = 0, above_since_ns_ = 0;
  bool declared_ = false;
};

}  // namespace fsvf::mvm
