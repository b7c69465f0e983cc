#pragma once
// Test fixtures shared by the MVM and core tests: the DTV design model (numbers from the project
// brief, until config/vehicles/ is used) and a small three-pad mission.
#include "common/params/vehicle_params.hpp"
#include "flight_sw/config/flight_sw_params.hpp"

namespace fsvf::fsw::test {

inline VehicleParams DtvVehicle() {
  VehicleParams v;
  v.name = "dtv_single";
  v.mass.mass_wet_kg = 61.6;
  v.mass.mass_dry_kg = 52.0;
  v.mass.inertia_diag_kgm2 = Vec3(1.2, 8.0, 8.0);
  v.mass.height_m = 1.2;
  v.engine.engine_count = 1;
  v.engine.thrust_min_N = 130.0;
  v.engine.thrust_max_N = 900.0;
  v.engine.thrust_rate_max_Nps = 600.0;
  v.engine.time_constant_s = 0.35;
  v.engine.alpha_s_per_m = 4e-5;
  v.engine.beta_per_m = 1e-4;
  v.engine.nu_D = 0.05;
  v.engine.startup_time_s = 3.0;
  v.engine.lever_thrust_m = 0.6;
  v.vanes.deflection_max_rad = 30.0 * kDegToRad;
  v.vanes.rate_max_radps = 300.0 * kDegToRad;
  v.vanes.time_constant_s = 0.03;
  v.vanes.roll_gain_m = 0.05;
  v.aero.cd_area_axial_m2 = 0.08;
  v.aero.cd_area_lateral_m2 = 0.45;
  v.aero.ram_drag_s_per_m = 1.0 / 450.0;
  v.aero.lever_pressure_m = 0.1;
  return v;
}

/// Pads: 0 takeoff [0,0,0], 1 landing [0,-100,50], 2 abort_west [0,-40,-40], 3 abort_east [0,30,0].
/// Ascent to [100,-50,25]; abort pads 0, 2, 3; no retargets (tests add them).
inline FlightSwParams ThreePadParams() {
  FlightSwParams p;
  p.targets.pads = {{"takeoff", Vec3(0, 0, 0)},
                    {"landing", Vec3(0, -100, 50)},
                    {"abort_west", Vec3(0, -40, -40)},
                    {"abort_east", Vec3(0, 30, 0)}};
  p.targets.takeoff_pad = 0;
  p.targets.landing_pad = 1;
  p.targets.has_ascent = true;
  p.targets.ascent_r_I_m = Vec3(100, -50, 25);
  p.targets.abort_pads = {0, 2, 3};
  p.engine_start_time_ns = kNsPerSecond;
  p.control.period_s = 0.01;
  return p;
}

}  // namespace fsvf::fsw::test
