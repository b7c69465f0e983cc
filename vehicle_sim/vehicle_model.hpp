#pragma once
// Pure 6-DoF vehicle dynamics (reference eq. 1, 2, 6a, 6b, 7, 8, 9a, 9b, 16-18): the right-hand side
// integrated by CVODE. No state besides the arguments; see docs/vehicle_sim.md for every equation.
#include <array>

#include "common/math/types.hpp"
#include "common/params/vehicle_params.hpp"
#include "vehicle_sim/sim_mission.hpp"

namespace fsvf::vsim {

/// Layout of the integrated state vector X (14 rigid-body states + 4 actuator states).
enum StateIndex : int {
  kMass = 0,            ///< m [kg]
  kPos = 1,             ///< r_I [m] (3)
  kVel = 4,             ///< v_I [m/s] (3)
  kQuat = 7,            ///< q_BI scalar first (4)
  kRate = 11,           ///< w_B [rad/s] (3)
  kThrustGross = 14,    ///< engine gross thrust [N]
  kVanePitch = 15,      ///< vane pitch deflection [rad]
  kVaneYaw = 16,        ///< vane yaw deflection [rad]
  kVaneRoll = 17,       ///< differential (roll) deflection [rad]
  kNumStates = 18,
};
using StateVector = std::array<double, kNumStates>;

/// Model constants, derived once from the vehicle file, the mission environment and dispersions.
struct ModelParams {
  double mass_dry_kg = 0.0;
  Vec3 inertia_kgm2 = Vec3::Ones();  ///< incl. the inertia dispersion
  double gravity_mps2 = 9.80665;
  double lever_thrust_m = 0.0;       ///< l_T incl. the CoM dispersion offset
  double lever_pressure_m = 0.0;     ///< l_P incl. the CoP and CoM dispersion offsets
  double cd_area_axial_m2 = 0.0;     ///< incl. the drag-scale and axial/lateral dispersions
  double cd_area_lateral_m2 = 0.0;
  double ram_drag_s_per_m = 0.0;
  double alpha_s_per_m = 0.0;        ///< incl. the TSFC dispersion
  double beta_per_m = 0.0;
  double nu_D = 0.0;
  double vane_design_max_rad = 0.0;  ///< deflection at which the vane loss reaches nu_D
  double engine_tau_s = 1.0;         ///< incl. the time-constant dispersion
  double vane_tau_s = 1.0;           ///< incl. the vane-lag dispersion
  double thrust_efficiency = 1.0;    ///< hidden truth factor (dispersion): produced per gross thrust
  double vane_rate_radps = 1.0;
  double roll_gain_m = 0.0;
  double pad_altitude_m = 0.0;
  double temperature_offset_K = 0.0;
};

[[nodiscard]] ModelParams MakeModelParams(const VehicleParams& v, const EnvironmentParams& env,
                                          const DispersionParams& disp);

/// What the engine is asked to follow over a step (engine logic runs at step boundaries).
enum class ThrustTarget { kHold, kIdle, kCommand, kZero };

/// Inputs held constant over one integration segment (compared bytewise to skip CVodeReInit).
struct ModelInput {
  ThrustTarget thrust_target = ThrustTarget::kHold;  ///< kHold: engine off, thrust frozen at 0
  double thrust_cmd_gross_N = 0.0;  ///< gross thrust asked for: the command / the reported efficiency
  double thrust_min_N = 0.0;      ///< currently available gross range (sea level), after faults
  double thrust_max_N = 0.0;
  double thrust_rate_max_Nps = 0.0;  ///< currently available spool rate (engine out: (n-1)/n)
  double efficiency = 1.0;        ///< produced per gross thrust, reported (faults); x ModelParams::thrust_efficiency
  double vane_cmd_rad[3] = {};    ///< pitch, yaw, roll commands
  double vane_max_rad = 0.0;      ///< currently available vane limit (fault)
  Vec3 wind_I_mps = Vec3::Zero();
  bool on_ground = false;         ///< resting: kinematic states frozen
  bool fuel_empty = false;        ///< no fuel flow

  bool operator==(const ModelInput&) const = default;
};

/// Forces and moments at a state (for the truth output and tests).
struct ModelForces {
  double thrust_N = 0.0;              ///< |T| produced (after efficiency and vane loss)
  double vane_loss_fraction = 0.0;
  Vec3 thrust_B_N = Vec3::Zero();
  Vec3 aero_B_N = Vec3::Zero();       ///< atmospheric drag + ram drag
  Vec3 moment_B_Nm = Vec3::Zero();
  Vec3 specific_force_I_mps2 = Vec3::Zero();  ///< non-gravitational acceleration in I
  double density_kgpm3 = 0.0;
  double thrust_max_at_h_N = 0.0;     ///< T_max(h) = T_max (1 - beta h), eq. 18
  Vec3 v_air_B_mps = Vec3::Zero();
};

/// dX/dt (eq. 1, 2, 6a, 6b; actuator lags eq. 17). `forces` (optional) receives the breakdown.
void Derivatives(const double* x, const ModelInput& in, const ModelParams& p, double* xdot,
                 ModelForces* forces = nullptr);

/// Net vertical non-gravitational force minus weight [N]: > 0 means the vehicle lifts off.
[[nodiscard]] double LiftoffMargin(const double* x, const ModelInput& in, const ModelParams& p);

/// Thrust direction in B for vane deflections (eq. 16 style): d_B = R_y(dp) R_z(dy) x_B.
[[nodiscard]] Vec3 ThrustDirectionBody(double vane_pitch_rad, double vane_yaw_rad);

}  // namespace fsvf::vsim
