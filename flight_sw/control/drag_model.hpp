#pragma once
// Predicted aerodynamic and ram drag (reference eq. 9) from the design model's aero parameters, for
// the controller's feed-forward. Air-relative velocity v_air = v - wind, split along and across x_B:
//   D_aero_B = -1/2 rho (CdA_axial |v_ax| v_ax x_B + CdA_lateral |v_perp| v_perp)   (eq. 9a)
//   D_ram_B  = -k |T| v_perp                                                         (eq. 9b)
// The aerodynamic part acts at the centre of pressure l_P along +x_B; ram drag at the CoM.
#include "common/math/types.hpp"
#include "common/params/vehicle_params.hpp"

namespace fsvf::control {

struct DragPrediction {
  Vec3 force_I_N = Vec3::Zero();    ///< aero + ram drag force in I
  Vec3 moment_B_Nm = Vec3::Zero();  ///< moment of the drag about the CoM, in B
};

[[nodiscard]] DragPrediction PredictDrag(const AeroParams& aero, double air_density_kgpm3,
                                         const Mat3& R_IB, const Vec3& v_air_I_mps,
                                         double thrust_N);

}  // namespace fsvf::control
