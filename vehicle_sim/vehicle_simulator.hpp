#pragma once
// The vehicle/environment/sensor simulator run by the FES (in process) and the SVF (vehicle_sim).
//
//   VehicleSimulator sim(vehicle, mission);
//   for (;;) { auto frame = sim.Sense(); cmd = flight_sw(frame); sim.Advance(t_next, cmd); }
//
// Advance() integrates the 6-DoF model with CVODE over [Now, t_next], holding the command constant.
// Off-nominal events in the cyclic path never throw: they set StepStatus and counters.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/msg/messages.hpp"
#include "vehicle_sim/sim_mission.hpp"
#include "common/params/vehicle_params.hpp"
#include "common/time/time.hpp"
#include "vehicle_sim/environment.hpp"
#include "vehicle_sim/vehicle_model.hpp"

namespace fsvf::vsim {

/// Height above the ground [m] the vehicle must have reached after lift-off before a ground contact
/// counts as the flight's touchdown (below it: a lift-off bounce, counted in liftoff_bounces).
inline constexpr double kTouchdownArmHeight_m = 0.5;

enum class StepStatus : std::uint8_t {
  kOk = 0,
  kIntegratorRecovered = 1,  ///< CVODE failed; the segment was finished with fixed-step RK4
  kInvalidCommand = 2,       ///< non-finite command: the previous command was held
  kInvalidTime = 3,          ///< t_next <= Now(): nothing done
};
[[nodiscard]] const char* ToString(StepStatus s);

/// Seeds of the two random streams (sensor noise, turbulence), both derived from the mission seed.
[[nodiscard]] inline std::uint64_t SensorSeed(std::uint64_t mission_seed) { return mission_seed; }
[[nodiscard]] inline std::uint64_t TurbulenceSeed(std::uint64_t mission_seed) {
  return mission_seed ^ 0x9E3779B97F4A7C15ULL;
}

struct SimCounters {
  std::int64_t advances = 0;
  std::int64_t rhs_evals = 0;           ///< CVODE right-hand-side evaluations
  std::int64_t cvode_steps = 0;         ///< CVODE internal steps
  std::int64_t reinits = 0;             ///< CVodeReInit calls (input changes, events)
  std::int64_t reinits_skipped = 0;     ///< steps continued without reinit (input unchanged)
  std::int64_t error_test_failures = 0;
  std::int64_t root_events = 0;         ///< touchdown / liftoff roots found
  std::int64_t integration_failures = 0;
  std::int64_t rk4_fallback_steps = 0;
  std::int64_t invalid_commands = 0;
  std::int64_t invalid_times = 0;
  std::int64_t faults_applied = 0;
  std::int64_t touchdowns = 0;
  std::int64_t liftoffs = 0;
  std::int64_t missed_touchdowns = 0;  ///< below ground at a segment end, root not seen (clamped)
  std::int64_t liftoff_bounces = 0;    ///< ground contacts before the first climb above kTouchdownArmHeight_m
};

/// True state, actuator states, environment and force breakdown at Now().
struct TruthState {
  TimeNs t_ns = 0;
  double mass_kg = 0.0;
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  Quat q_BI = Quat(1, 0, 0, 0);   ///< as integrated (not renormalised)
  Vec3 w_B_radps = Vec3::Zero();
  double thrust_gross_N = 0.0;    ///< engine state (eq. 17)
  double thrust_N = 0.0;          ///< produced |T| after efficiency and vane loss
  double vane_rad[3] = {};        ///< pitch, yaw, roll deflections (effective, within the limit)
  Vec3 wind_I_mps = Vec3::Zero(); ///< wind held over the last step
  Vec3 thrust_B_N = Vec3::Zero();
  Vec3 aero_B_N = Vec3::Zero();
  Vec3 moment_B_Nm = Vec3::Zero();
  double density_kgpm3 = 0.0;
  double tilt_rad = 0.0;
  msg::EngineState engine_state = msg::EngineState::kOff;
  bool on_ground = true;
  double thrust_min_avail_N = 0.0;  ///< currently available gross range (after faults), sea level
  double thrust_max_avail_N = 0.0;
  double vane_max_avail_rad = 0.0;
  double efficiency = 1.0;          ///< produced / gross thrust: fault x dispersion (truth)
  int engines_running = 1;          ///< of the lumped set (engine_out faults stop one each)
  double fuel_used_kg = 0.0;
};

struct TouchdownRecord {
  TimeNs t_ns = 0;
  double t_s = 0.0;                ///< root time as found by CVODE (not rounded to ns)
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  double vertical_speed_mps = 0.0; ///< v_up at contact (negative when descending)
  double tilt_rad = 0.0;
  double rate_norm_radps = 0.0;
  double fuel_used_kg = 0.0;
  double mass_kg = 0.0;
  std::string pad_name;            ///< pad the error refers to (mission touchdown_pad)
  Vec3 pad_error_I_m = Vec3::Zero();  ///< r - r_pad
  double position_error_m = 0.0;   ///< horizontal distance to the pad
};

/// The truth just after the first propulsion fault (thrust_range, thrust_efficiency, engine_out; not
/// vane_range) applied in flight before the touchdown: the input of the braking bound (braking_bound.hpp).
struct PropulsionFaultState {
  double t_s = 0.0;
  FaultType type = FaultType::kThrustRange;
  StateVector x{};   ///< after the fault's effect (engine_out: gross thrust scaled)
  ModelInput input;  ///< in effect after it (range, rate, efficiency, wind held over the step)
};

class VehicleSimulator {
 public:
  /// Throws std::invalid_argument on inconsistent parameters (files are validated by the loaders).
  VehicleSimulator(const VehicleParams& vehicle, const SimMissionParams& mission);
  ~VehicleSimulator();
  VehicleSimulator(const VehicleSimulator&) = delete;
  VehicleSimulator& operator=(const VehicleSimulator&) = delete;

  /// Navigation solution + engine status at Now() with seeded noise and bias.
  [[nodiscard]] msg::SensorFrame Sense();
  /// Integrates [Now, t_next] with `cmd` held; applies faults and engine events at their times.
  StepStatus Advance(TimeNs t_next_ns, const msg::ActuatorCommand& cmd);

  [[nodiscard]] TimeNs Now() const { return now_ns_; }
  [[nodiscard]] const TruthState& Truth() const { return truth_; }
  [[nodiscard]] const std::optional<TouchdownRecord>& Touchdown() const { return touchdown_; }
  [[nodiscard]] SimCounters Counters() const { return counters_; }
  [[nodiscard]] const ModelParams& Model() const { return model_; }
  [[nodiscard]] const StateVector& State() const { return x_; }
  /// Captured only; the integrated flight does not depend on it.
  [[nodiscard]] const std::optional<PropulsionFaultState>& PropulsionFault() const { return propulsion_fault_; }

 private:
  enum class EngineMode { kOff, kStarting, kRunning, kShutdown, kFailed };

  void InitCvode();
  void ReInit(double t_s);
  void HarvestCvodeCounters();
  ModelInput MakeInput() const;
  void EngineBoundary(TimeNs t_ns);
  void ApplyFaults(TimeNs t_ns);
  void HandleRoot(double t_s);
  void LiftoffIfThrustExceedsWeight();
  void Rk4(double t0_s, double t1_s);
  void UpdateTruth();
  void RecordTouchdown(double t_s);
  TimeNs NextEventNs(TimeNs after_ns, TimeNs until_ns) const;

  VehicleParams vehicle_;
  SimMissionParams mission_;
  ModelParams model_;
  WindModel wind_;
  std::mt19937_64 sensor_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};

  TimeNs now_ns_ = 0;
  StateVector x_{};
  double mass_initial_kg_ = 0.0;
  EngineMode engine_mode_ = EngineMode::kOff;
  TimeNs engine_start_ns_ = 0;
  double thrust_min_avail_N_ = 0.0;
  double thrust_max_avail_N_ = 0.0;
  double vane_max_avail_rad_ = 0.0;
  double thrust_rate_avail_Nps_ = 0.0;  ///< spool-rate limit of the running engines
  double efficiency_ = 1.0;       ///< reported efficiency (faults): the engine status and command scale
  int engines_running_ = 1;
  std::size_t next_fault_ = 0;
  bool on_ground_ = true;
  msg::ActuatorCommand cmd_{};   ///< last valid command
  Vec3 wind_I_mps_ = Vec3::Zero();
  ModelInput input_{};           ///< input CVODE currently integrates with
  bool need_reinit_ = true;

  struct Cvode;                  ///< SUNDIALS handles (kept out of this header)
  std::unique_ptr<Cvode> cv_;

  TruthState truth_;
  std::optional<TouchdownRecord> touchdown_;
  std::optional<PropulsionFaultState> propulsion_fault_;
  bool touchdown_armed_ = false;  // the vehicle has been above kTouchdownArmHeight_m: a contact is a landing
  SimCounters counters_;

  friend struct CvodeCallbacks;
};

}  // namespace fsvf::vsim
