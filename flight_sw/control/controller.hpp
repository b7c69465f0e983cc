#pragma once
// The control chain of one G&C period: position LQR -> desired force -> attitude LQR -> allocation.
// Pure: no threads, clocks, I/O or heap allocation in Step (fixed-size Eigen only).
#include "common/params/vehicle_params.hpp"
#include "flight_sw/control/allocation.hpp"
#include "flight_sw/control/attitude_controller.hpp"
#include "flight_sw/control/control_params.hpp"
#include "flight_sw/control/control_types.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"
#include "flight_sw/control/position_controller.hpp"

namespace fsvf::control {

class Controller {
 public:
  /// Computes the LQR gains (Riccati) from the design model; throws ConfigError/invalid_argument.
  Controller(const VehicleParams& design_model, const ControlParams& params);

  [[nodiscard]] ControlOutput Step(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                   const gnc::EngineLimits& limits,
                                   const Vec3& wind_est_I_mps = Vec3::Zero()) const;

  [[nodiscard]] const PositionController& Position() const { return position_; }
  [[nodiscard]] const AttitudeController& Attitude() const { return attitude_; }
  [[nodiscard]] const ControlParams& Params() const { return params_; }

 private:
  VehicleParams vehicle_;
  ControlParams params_;
  PositionController position_;
  AttitudeController attitude_;
};

}  // namespace fsvf::control
