#pragma once
// Environment models of the vehicle simulator: ISA atmosphere (troposphere) and wind
// (steady + discrete gusts + seeded Dryden turbulence). See docs/vehicle_sim.md.
#include <cstdint>
#include <random>

#include "common/math/types.hpp"
#include "common/time/time.hpp"
#include "vehicle_sim/sim_mission.hpp"

namespace fsvf::vsim {

struct AtmosphereSample {
  double temperature_K = 0.0;
  double pressure_Pa = 0.0;
  double density_kgpm3 = 0.0;
};

/// ISA troposphere (0..11 km geopotential): T = T0 + dT - L h, p = p0 (1 - L h / T0)^(g0 / (R L)),
/// rho = p / (R T). `temperature_offset_K` shifts temperature only (ISA + dT day, pressure unchanged).
/// Altitudes above 11 km are clamped (the DTV never gets there).
[[nodiscard]] AtmosphereSample IsaTroposphere(double altitude_m, double temperature_offset_K = 0.0);

/// Discrete gust velocity at time t [s] (sum of the active gusts), in I.
[[nodiscard]] Vec3 GustVelocity(const WindParams& wind, double t_s);

/// Wind = steady + gusts + Dryden turbulence, held constant over each G&C step.
class WindModel {
 public:
  WindModel(const WindParams& params, std::uint64_t seed);

  /// Advances the turbulence filters by dt and returns the wind for the step [t, t + dt).
  /// height_m: CoM height above ground (for the Dryden scales); v_I_mps: vehicle velocity.
  Vec3 Step(TimeNs t_ns, TimeNs dt_ns, double height_m, const Vec3& v_I_mps);

  [[nodiscard]] const Vec3& Turbulence() const { return turb_I_mps_; }

 private:
  WindParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec3 turb_w_ = Vec3::Zero();      ///< filter states in the wind frame [u (along mean wind), v, w (up)]
  Vec3 turb_I_mps_ = Vec3::Zero();
  bool started_ = false;
};

}  // namespace fsvf::vsim
