#pragma once
// The vehicle simulator's part of a mission file (config/missions/*.yaml): integrator, initial
// state, environment, sensors, faults, dispersions, open-loop profile. The header (name, seed, rate,
// pads) is common/params/mission_header.hpp; the flight_sw and pass_criteria sections are skipped
// here and validated by their owners.
// SI units in code; the file uses units in key names (deg converted to rad at load).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config/config_node.hpp"
#include "common/math/types.hpp"
#include "common/params/mission_header.hpp"
#include "common/params/vehicle_params.hpp"

namespace fsvf {

struct IntegratorParams {
  std::string method = "adams";  ///< adams (fixed-point iteration) or bdf (Newton, dense)
  double rel_tol = 1e-6;
  double abs_tol = 1e-6;
  double max_step_s = 0.0;       ///< 0: no limit beyond the G&C step
  int max_order = 0;             ///< 0: CVODE default (12 Adams, 5 BDF)
  int max_num_steps = 5000;      ///< per Advance segment
  int max_nonlin_iters = 3;      ///< CVODE corrector iterations per step (CVodeSetMaxNonlinIters)
  double nonlin_conv_coef = 0.1; ///< CVodeSetNonlinConvCoef
  bool init_step_from_last = true;  ///< after a reinit, start from the last step size
};

/// Optional override of the initial state (default: resting on the takeoff pad, upright, engine off).
struct InitialStateParams {
  Vec3 r_I_m = Vec3::Zero();     ///< default: takeoff pad
  bool r_given = false;
  Vec3 v_I_mps = Vec3::Zero();
  Quat q_BI = Quat(1, 0, 0, 0);  ///< `q_BI`, or upright turned by `heading_deg` about Up (I_x)
  double heading_rad = 0.0;      ///< the `heading_deg` read (0 when q_BI is given)
  Vec3 w_B_radps = Vec3::Zero();
  double mass_kg = 0.0;          ///< 0: wet mass
  bool engine_running = false;   ///< start with the engine running (skips the start sequence)
  double thrust_N = 0.0;         ///< initial gross thrust when running
};

struct AtmosphereParams {
  double pad_altitude_m = 0.0;        ///< geopotential altitude of the ground above mean sea level
  double temperature_offset_K = 0.0;  ///< ISA + dT day
};

enum class GustShape { kStep, kOneMinusCos };

struct GustParams {
  double start_s = 0.0;
  double duration_s = 0.0;
  double speed_mps = 0.0;
  Vec3 towards_I = Vec3::Zero();  ///< unit vector the air moves towards (UEN), e.g. West = [0,-1,0]
  GustShape shape = GustShape::kStep;
  double ramp_s = 0.0;            ///< 1-cos ramp-up and ramp-down duration
};

struct TurbulenceParams {
  bool enabled = false;
  double wind_speed_20ft_mps = 0.0;  ///< W20 of MIL-F-8785C low-altitude model (sigma_w = 0.1 W20)
  double airspeed_min_mps = 5.0;     ///< floor on V in L/V (hover: the model needs a convection speed)
  double scale = 1.0;                ///< intensity multiplier (dispersion)
};

struct WindParams {
  Vec3 steady_I_mps = Vec3::Zero();
  std::vector<GustParams> gusts;
  TurbulenceParams turbulence;
};

struct EnvironmentParams {
  double gravity_mps2 = 9.80665;
  AtmosphereParams atmosphere;
  WindParams wind;
};

/// White noise (1-sigma, per axis) and constant bias of each navigation output.
struct SensorParams {
  double position_noise_m = 0.0;
  Vec3 position_bias_m = Vec3::Zero();
  double velocity_noise_mps = 0.0;
  Vec3 velocity_bias_mps = Vec3::Zero();
  double attitude_noise_rad = 0.0;     ///< small-angle rotation noise per body axis
  Vec3 attitude_bias_rad = Vec3::Zero();
  double rate_noise_radps = 0.0;
  Vec3 rate_bias_radps = Vec3::Zero();
  double mass_noise_kg = 0.0;
  double mass_bias_kg = 0.0;
  double thrust_noise_N = 0.0;
  double thrust_bias_N = 0.0;
};

enum class FaultType { kThrustRange, kVaneRange, kThrustEfficiency, kEngineOut };

struct FaultParams {
  FaultType type = FaultType::kThrustRange;
  double t_s = 0.0;
  double thrust_min_N = 0.0;   ///< kThrustRange: new available range (total, sea level)
  double thrust_max_N = 0.0;
  double vane_max_rad = 0.0;   ///< kVaneRange: new symmetric vane limit
  double efficiency = 1.0;     ///< kThrustEfficiency: thrust produced per gross thrust (0, 1]
  // kEngineOut: one more engine of the lumped set stops (vehicles with engine_count > 1 only).
};

/// Truth-model parameters a campaign perturbs (1 / 0 = nominal). The flight software's design
/// model never sees them (docs/vehicle_sim.md, "Faults and dispersions").
struct DispersionParams {
  double drag_scale = 1.0;          ///< multiplies both CdA values
  double cd_axial_scale = 1.0;      ///< multiplies CdA_axial (on top of drag_scale)
  double cd_lateral_scale = 1.0;    ///< multiplies CdA_lateral (on top of drag_scale)
  double cop_offset_m = 0.0;        ///< added to l_P
  double com_offset_m = 0.0;        ///< CoM moved along +x_B: l_T + d, l_P - d
  double inertia_scale = 1.0;       ///< multiplies the three principal inertias
  double engine_tau_scale = 1.0;    ///< multiplies the engine time constant
  double thrust_efficiency = 1.0;   ///< hidden produced/gross thrust factor (0, 1.2], not reported
  double tsfc_scale = 1.0;          ///< multiplies alpha (fuel flow per gross thrust)
  double vane_tau_scale = 1.0;      ///< multiplies the vane servo time constant
  double sensor_noise_scale = 1.0;  ///< multiplies every noise sigma (not the biases)
  double sensor_bias_scale = 1.0;   ///< multiplies every sensor bias
};

struct OpenLoopPoint {
  double t_s = 0.0;
  double thrust_N = 0.0;
  double vane_pitch_rad = 0.0;
  double vane_yaw_rad = 0.0;
  double vane_roll_rad = 0.0;
};

/// Command profile for the open-loop vehicle_sim run (linear interpolation, held after the last point).
struct OpenLoopParams {
  bool present = false;
  double engine_start_s = 0.0;
  double shutdown_s = -1.0;  ///< < 0: never
  std::vector<OpenLoopPoint> profile;
};

struct SimMissionParams {
  MissionHeader header;             ///< name, seed, duration, rate, pads (parsed once, shared)
  IntegratorParams integrator;
  std::string touchdown_pad;        ///< pad the touchdown error refers to ("" = landing, else takeoff)
  InitialStateParams initial;
  EnvironmentParams environment;
  SensorParams sensors;
  std::vector<FaultParams> faults;  ///< sorted by time
  DispersionParams dispersions;
  OpenLoopParams open_loop;
};

/// Reads the simulator's keys of a mission file (the header and `vehicle` already read), ignores
/// flight_sw and pass_criteria, rejects every other key of the file. The vehicle is needed to
/// validate what depends on it (engine_out needs engine_count > 1; the CoM offset stays above l_T).
[[nodiscard]] SimMissionParams ParseSimMission(ConfigNode& root, const MissionHeader& header,
                                               const VehicleParams& vehicle);

struct LoadedMission {
  VehicleParams vehicle;
  SimMissionParams mission;
  ConfigNode vehicle_root;   ///< for vehicle.resolved.yaml
  ConfigNode mission_root;   ///< every owner's part is read from here (config.resolved.yaml)
  std::string mission_path;
};

/// Loads a mission file (with overrides) and its vehicle file (or `vehicle_override`), and parses
/// the header and the simulator's part.
[[nodiscard]] LoadedMission LoadSimMission(const std::string& mission_path,
                                           const std::string& vehicle_override = "",
                                           const std::vector<ConfigOverride>& overrides = {});

}  // namespace fsvf
