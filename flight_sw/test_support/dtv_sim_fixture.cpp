#include "flight_sw/test_support/dtv_sim_fixture.hpp"

namespace fsvf::control::testsim {

VehicleParams DtvParams() {
  VehicleParams p;
  p.name = "dtv_test";
  p.mass.mass_wet_kg = 61.6;
  p.mass.mass_dry_kg = 52.0;
  p.mass.inertia_diag_kgm2 = Vec3(1.2, 8.0, 8.0);
  p.mass.height_m = 1.2;
  p.engine.thrust_min_N = 130.0;
  p.engine.thrust_max_N = 900.0;
  p.engine.thrust_rate_max_Nps = 600.0;
  p.engine.time_constant_s = 0.35;
  p.engine.alpha_s_per_m = 4e-5;
  p.engine.beta_per_m = 1e-4;
  p.engine.nu_D = 0.05;
  p.engine.lever_thrust_m = 0.6;
  p.vanes.deflection_max_rad = 30.0 * kDegToRad;
  p.vanes.rate_max_radps = 300.0 * kDegToRad;
  p.vanes.time_constant_s = 0.03;
  p.vanes.roll_gain_m = 0.05;
  p.aero.cd_area_axial_m2 = 0.08;
  p.aero.cd_area_lateral_m2 = 0.45;
  p.aero.ram_drag_s_per_m = 1.0 / 450.0;
  p.aero.lever_pressure_m = 0.1;
  return p;
}

}  // namespace fsvf::control::testsim
