#include "flight_sw/control/drag_model.hpp"

#include <cmath>

namespace fsvf::control {

DragPrediction PredictDrag(const AeroParams& aero, double air_density_kgpm3, const Mat3& R_IB,
                           const Vec3& v_air_I_mps, double thrust_N) {
  const Vec3 v_B = R_IB.transpose() * v_air_I_mps;
  const double v_ax = v_B.x();
  const Vec3 v_perp(0.0, v_B.y(), v_B.z());
  const double qbar = 0.5 * air_density_kgpm3 * v_B.norm();
  Vec3 aero_B = -qbar * aero.cd_area_lateral_m2 * v_perp;
  aero_B.x() = -qbar * aero.cd_area_axial_m2 * v_ax;
  const Vec3 drag_B = aero_B - aero.ram_drag_s_per_m * std::abs(thrust_N) * v_perp;
  DragPrediction d;
  d.force_I_N = R_IB * drag_B;
  d.moment_B_Nm = Vec3(aero.lever_pressure_m, 0.0, 0.0).cross(drag_B);
  return d;
}

}  // namespace fsvf::control
