#include "common/params/vehicle_loader.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fsvf {

VehicleParams LoadVehicle(ConfigNode& root) {
  VehicleParams p;
  p.name = root.String("name");
  (void)root.String("description", "");

  ConfigNode mass = root.Child("mass");
  p.mass.mass_wet_kg = mass.Number("mass_wet_kg", Range::Positive());
  p.mass.mass_dry_kg = mass.Number("mass_dry_kg", Range::Positive());
  if (p.mass.mass_dry_kg > p.mass.mass_wet_kg) {
    std::ostringstream why;
    why << "dry mass " << p.mass.mass_dry_kg << " kg above wet mass " << p.mass.mass_wet_kg << " kg";
    mass.Fail("mass_dry_kg", why.str());
  }
  p.mass.inertia_diag_kgm2 = mass.Vector3("inertia_diag_kgm2", Range::Positive());
  p.mass.height_m = mass.Number("height_m", Range::Positive());
  mass.Finish();

  ConfigNode eng = root.Child("engine");
  p.engine.engine_count = eng.Integer("engine_count", Range::Between(1, 8));
  p.engine.thrust_min_N = eng.Number("thrust_min_N", Range::NonNegative());
  p.engine.thrust_max_N = eng.Number("thrust_max_N", Range::Positive());
  if (p.engine.thrust_min_N >= p.engine.thrust_max_N) {
    eng.Fail("thrust_min_N", "must be below thrust_max_N");
  }
  p.engine.thrust_rate_max_Nps = eng.Number("thrust_rate_max_Nps", Range::Positive());
  p.engine.time_constant_s = eng.Number("time_constant_s", Range::Positive());
  p.engine.alpha_s_per_m = eng.Number("alpha_s_per_m", Range::Between(0.0, 1.0e-2));
  p.engine.beta_per_m = eng.Number("beta_per_m", Range::Between(0.0, 1.0e-2));
  p.engine.nu_D = eng.Number("nu_D", Range::Between(0.0, 0.9));
  p.engine.startup_time_s = eng.Number("startup_time_s", Range::NonNegative());
  p.engine.lever_thrust_m = eng.Number("lever_thrust_m", Range::Positive());
  eng.Finish();

  ConfigNode vanes = root.Child("vanes");
  p.vanes.deflection_max_rad = vanes.Number("deflection_max_deg", Range{0.0, 60.0, true, false}) * kDegToRad;
  p.vanes.rate_max_radps = vanes.Number("rate_max_degps", Range::Positive()) * kDegToRad;
  p.vanes.time_constant_s = vanes.Number("time_constant_s", Range::Positive());
  p.vanes.roll_gain_m = vanes.Number("roll_gain_m", Range::Positive());
  vanes.Finish();

  ConfigNode aero = root.Child("aero");
  p.aero.cd_area_axial_m2 = aero.Number("cd_area_axial_m2", Range::NonNegative());
  p.aero.cd_area_lateral_m2 = aero.Number("cd_area_lateral_m2", Range::NonNegative());
  p.aero.ram_drag_s_per_m = aero.Number("ram_drag_s_per_m", Range::NonNegative());
  p.aero.lever_pressure_m = aero.Number("lever_pressure_m", Range::Between(-5.0, 5.0));
  aero.Finish();

  root.Finish();
  return p;
}

VehicleParams LoadVehicleFile(const std::string& path, ConfigNode* resolved) {
  ConfigNode root = ConfigNode::LoadFile(path);
  VehicleParams p = LoadVehicle(root);
  if (resolved != nullptr) *resolved = root;
  return p;
}

void ValidateVehicle(const VehicleParams& p) {
  auto demand = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("VehicleParams: ") + what);
  };
  demand(p.mass.mass_wet_kg > 0 && p.mass.mass_dry_kg > 0, "masses must be positive");
  demand(p.mass.mass_dry_kg <= p.mass.mass_wet_kg, "dry mass above wet mass");
  demand((p.mass.inertia_diag_kgm2.array() > 0).all(), "inertia must be positive");
  demand(p.engine.thrust_min_N >= 0 && p.engine.thrust_min_N < p.engine.thrust_max_N,
         "need 0 <= thrust_min_N < thrust_max_N");
  demand(p.engine.thrust_rate_max_Nps > 0 && p.engine.time_constant_s > 0, "engine dynamics");
  demand(p.engine.alpha_s_per_m >= 0 && p.engine.beta_per_m >= 0, "alpha, beta >= 0");
  demand(p.engine.nu_D >= 0 && p.engine.nu_D < 1, "0 <= nu_D < 1");
  demand(p.vanes.deflection_max_rad > 0 && p.vanes.rate_max_radps > 0 && p.vanes.time_constant_s > 0,
         "vane limits");
  demand(p.aero.cd_area_axial_m2 >= 0 && p.aero.cd_area_lateral_m2 >= 0 &&
             p.aero.ram_drag_s_per_m >= 0,
         "aero coefficients >= 0");
  demand(std::isfinite(p.aero.lever_pressure_m) && std::isfinite(p.engine.lever_thrust_m), "levers");
}

}  // namespace fsvf
