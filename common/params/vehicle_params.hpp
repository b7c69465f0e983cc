#pragma once
// Vehicle parameters (one config/vehicles/*.yaml file), shared by the vehicle simulator (truth model)
// and the flight software (its design model: LQR gains, allocation, guidance problem data).
// SI units everywhere; the unit is in each name. Frames: body B (x along the thrust axis, from the
// nozzle towards the nose), inertial I (Up-East-North). See docs/architecture.md, "Vehicle model".
#include <string>

#include "common/math/types.hpp"

namespace fsvf {

struct MassParams {
  double mass_wet_kg = 0;     ///< take-off mass with full tanks
  double mass_dry_kg = 0;     ///< mass with empty tanks (fuel = wet - dry)
  Vec3 inertia_diag_kgm2 = Vec3::Zero();  ///< principal inertia about the CoM, body axes [Ixx, Iyy, Izz]
  double height_m = 0;        ///< overall height (for plots and ground contact)
};

struct EngineParams {
  int engine_count = 1;            ///< engines lumped into one equivalent thrust line
  double thrust_min_N = 0;         ///< idle thrust (total of all engines)
  double thrust_max_N = 0;         ///< maximum thrust at sea level (total)
  double thrust_rate_max_Nps = 0;  ///< spool-rate limit |dT/dt| (eq. 17)
  double time_constant_s = 0;      ///< first-order spool lag (eq. 17)
  double alpha_s_per_m = 0;        ///< fuel use m_dot = -alpha |T| (eq. 1), = 1/(Isp g0)
  double beta_per_m = 0;           ///< altitude loss: T_max(h) = T_max (1 - beta h) (eq. 18)
  double nu_D = 0;                 ///< vane drag: thrust loss fraction at full vane deflection (eq. 18)
  double startup_time_s = 0;       ///< start sequence duration until idle thrust is controllable
  double lever_thrust_m = 0;       ///< l_T: CoM to vane hinge line along -x_B (eq. 8)
};

struct VaneParams {
  double deflection_max_rad = 0;   ///< symmetric deflection limit of each vane pair (eq. 16)
  double rate_max_radps = 0;       ///< servo rate limit
  double time_constant_s = 0;      ///< servo first-order lag
  double roll_gain_m = 0;          ///< roll moment per unit thrust per rad of differential vane [N m/(N rad)]
};

struct AeroParams {
  double cd_area_axial_m2 = 0;     ///< C_D * A along x_B (eq. 9a)
  double cd_area_lateral_m2 = 0;   ///< C_D * A across x_B (eq. 9a)
  double ram_drag_s_per_m = 0;     ///< ram drag D_ram = k |T| v_air_perp (eq. 9b), k = 1 / v_exhaust
  double lever_pressure_m = 0;     ///< l_P: CoM to centre of pressure along +x_B (negative: below CoM)
};

struct VehicleParams {
  std::string name;
  MassParams mass;
  EngineParams engine;
  VaneParams vanes;
  AeroParams aero;
};

}  // namespace fsvf
