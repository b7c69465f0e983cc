#pragma once
#include <optional>

// The control chain of one G&C period: position LQR -> desired force -> attitude LQR -> allocation.
// Pure: no threads, clocks, I/O or heap allocation in Step (fixed-size Eigen only).
#include "common/params/vehicle_params.hpp"
#include "flight_sw/control/allocation.hpp"
#include "flight_sw/control/attitude_controller.hpp"
#include "flight_sw/control/control_params.hpp"
#include "flight_sw/control/control_types.hpp"
#include "flight_sw/control/disturbance_observer.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"
#include "flight_sw/control/position_controller.hpp"
#include "flight_sw/control/touchdown_gate.hpp"

namespace fsvf::control {

/// Body-tilt cap for touchdown at a height above the landing pad and a horizontal position error:
/// tilt_max_rad at and below height_m, + ramp_rad_per_m per metre above, + offset_ramp_rad_per_m
/// per metre of error beyond offset_m; +infinity (no cap) when disabled or the height is not known
/// (not landing). A negative height (below the pad's level) is at the floor.
[[nodiscard]] double TouchdownTiltCap(const TouchdownAttitudeParams& params,
                                      std::optional<double> height_above_pad_m,
                                      double horizontal_error_m);

class Controller {
 public:
  /// Computes the LQR gains (Riccati) from the design model; throws ConfigError/invalid_argument.
  Controller(const VehicleParams& design_model, const ControlParams& params);

  /// One G&C period: updates the disturbance observer with this sample, computes the command with
  /// its estimate, then predicts the observer over the period with the force the command produces.
  /// Call once per period, with consecutive nav.t_ns (a gap restarts the estimate).
  /// height_above_pad_m: the vehicle's height above the landing pad while landing guidance is
  /// active (null otherwise); near the pad it caps the body tilt (TouchdownTiltCap) and gates the
  /// descent (UpdateTouchdownGate: while the vehicle is pushed, the vertical speed reference is the
  /// gate's hold speed; a null height resets the gate).
  [[nodiscard]] ControlOutput Step(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                   const gnc::EngineLimits& limits,
                                   const Vec3& wind_est_I_mps = Vec3::Zero(),
                                   std::optional<double> height_above_pad_m = std::nullopt);

  /// The same law with the disturbance estimate held as it is (no observer update): for analysis
  /// and for tests of the LQR chain alone (a new controller's estimate is zero).
  [[nodiscard]] ControlOutput Step(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                   const gnc::EngineLimits& limits,
                                   const Vec3& wind_est_I_mps = Vec3::Zero(),
                                   std::optional<double> height_above_pad_m = std::nullopt) const;

  /// Forgets the estimates (disturbance, thrust gain). airborne: at the next sample estimate at once (control starts in flight)
  /// instead of waiting for liftoff_height_m of climb.
  void ResetDisturbanceEstimate(bool airborne);

  /// Forgets the touchdown gate's state (hold-time account included).
  void ResetTouchdownGate();

  [[nodiscard]] const TouchdownGateState& TouchdownGate() const { return gate_; }
  [[nodiscard]] const DisturbanceObserverState& DisturbanceEstimate() const { return estimate_; }
  [[nodiscard]] const ThrustGainState& ThrustGainEstimate() const { return thrust_gain_; }
  [[nodiscard]] const DisturbanceObserver& Observer() const { return observer_; }
  [[nodiscard]] const PositionController& Position() const { return position_; }
  [[nodiscard]] const AttitudeController& Attitude() const { return attitude_; }
  [[nodiscard]] const ControlParams& Params() const { return params_; }

 private:
  [[nodiscard]] ControlOutput Evaluate(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                       const gnc::EngineLimits& limits, const Vec3& wind_est_I_mps,
                                       const Vec3& disturbance_I_mps2,
                                       std::optional<double> height_above_pad_m,
                                       double thrust_gain) const;
  /// The non-const Step after the touchdown gate: observer update, command, observer prediction.
  [[nodiscard]] ControlOutput StepWithEstimator(const gnc::PositionReference& ref,
                                                const gnc::NavState& nav,
                                                const gnc::EngineLimits& limits,
                                                const Vec3& wind_est_I_mps,
                                                std::optional<double> height_above_pad_m);
  /// While the gate holds: the vertical speed reference is the hold speed and the tilt cap's height
  /// at least the gate's (no-op without a height).
  void ApplyGateHold(gnc::PositionReference& ref, std::optional<double>& height_above_pad_m) const;
  [[nodiscard]] static TouchdownGateInput GateInput(const gnc::PositionReference& ref,
                                                    const gnc::NavState& nav,
                                                    std::optional<double> height_above_pad_m);
  /// Acceleration of the force the command produces over the period (observer input).
  [[nodiscard]] Vec3 ModelAcceleration(const gnc::NavState& nav, const ControlOutput& out) const;

  VehicleParams vehicle_;
  ControlParams params_;
  PositionController position_;
  AttitudeController attitude_;
  DisturbanceObserver observer_;
  DisturbanceObserverState estimate_;
  ThrustGainState thrust_gain_;
  TouchdownGateState gate_;
};

}  // namespace fsvf::control
