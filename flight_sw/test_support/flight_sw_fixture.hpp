#pragma once
// Test fixtures of the MVM, core and executive tests (and fsw_bench): the DTV design model with its
// engine start-up, a small three-pad mission, and the one kinematic stand-in vehicle.
#include "common/msg/messages.hpp"
#include "common/params/vehicle_params.hpp"
#include "common/time/time.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/core/flight_log.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::fsw::test {

/// The DTV design model of the control tests, single engine, 3 s engine start-up.
[[nodiscard]] VehicleParams DtvVehicle();

/// Pads: 0 takeoff [0,0,0], 1 landing [0,-100,50], 2 abort_west [0,-40,-40], 3 abort_east [0,30,0].
/// Ascent to [100,-50,25]; abort pads 0, 2, 3; no retargets (tests add them).
[[nodiscard]] FlightSwParams ThreePadParams();

struct KinematicVehicleParams {
  TimeNs period_ns = 10 * kNsPerMs;
  TimeNs startup_ns = 3 * kNsPerSecond;  ///< start request -> kRunning
  double mass_kg = 61.6;
  gnc::EngineLimits running{130.0, 900.0, 30.0 * kDegToRad};  ///< ranges reported once running
};
/// The stand-in for `vehicle` (its start-up time, engine ranges and wet mass) at `period_ns`.
[[nodiscard]] KinematicVehicleParams KinematicParamsOf(const VehicleParams& vehicle, TimeNs period_ns);

/// Kinematic stand-in for the vehicle: it follows the flight software's reference of the last period
/// exactly (the MVM and executive logic is under test, not the control loop). Engine: kStarting on a
/// start request while off, kRunning startup_ns after it (the ranges appear in the frame then), kOff on
/// a shutdown request. Ground: at or below the pad's altitude in guidance modes 1-3 it sits on the
/// ground with the touchdown flag set.
class KinematicVehicle {
 public:
  explicit KinematicVehicle(const KinematicVehicleParams& params = {});

  /// The frame the flight software reads next (tests may perturb it).
  [[nodiscard]] msg::SensorFrame& Frame() { return f_; }
  [[nodiscard]] const msg::SensorFrame& Frame() const { return f_; }
  /// One period after Step(): the engine from `cmd`, the motion from `log`'s reference, time + period.
  void Advance(const msg::ActuatorCommand& cmd, const FlightLogRow& log);
  /// Time of the first ground contact after lift-off; -1 if none yet.
  [[nodiscard]] TimeNs TouchdownTime() const { return touchdown_ns_; }

 private:
  KinematicVehicleParams params_;
  msg::SensorFrame f_;
  TimeNs start_request_ns_ = 0;
  TimeNs touchdown_ns_ = -1;
};

}  // namespace fsvf::fsw::test
