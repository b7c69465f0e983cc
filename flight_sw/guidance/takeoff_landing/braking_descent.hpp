#pragma once
// Braking descent of landing guidance after a thrust loss (the braking hand-over and the
// cannot_brake safe action, docs/flight_sw.md): a vertical speed profile that brakes at a fixed
// fraction of the deceleration the reported engine still has, so the descent ends at the touchdown
// speed at the ground instead of a step to it (a step after full braking undershoots the speed: a
// 0.37 m/s touchdown in the campaign). Pure, header-only.
#include <algorithm>
#include <cmath>

#include "common/math/types.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"

namespace fsvf::guidance {

struct BrakingDescentParams {
  double touchdown_speed_mps = 0.5;  ///< landing.descent_rate_mps
  double decel_fraction = 0.6;       ///< of the deceleration available at full thrust (margin to track)
  double decel_max_mps2 = 1.5;       ///< and at most this: a steep profile is met late, and the lag cannot follow it
  double flare_height_m = 0.7;       ///< the touchdown speed is reached here and held to the ground
  double engine_lag_s = 0.35;        ///< design engine time constant (lead on the speed reference)
  double lead_fraction = 0.5;        ///< of the lag-induced speed change taken as lead (the loop adds its own)
  double gravity_mps2 = 9.80665;
};

/// Vertical speed reference (down positive) and its rate, for height h above the pad:
/// v_prof(h) = sqrt(v_td^2 + 2 a max(h - h_flare, 0)), a = min(decel_fraction
/// (T_max / m - g), decel_max) (the last h_flare metres at v_td: the velocity loop's lag would
/// otherwise end the braking too fast). Faster than the profile:
/// track it (the controller saturates at full thrust until it meets it); slower: keep the present
/// speed until the profile comes down to it, never below the touchdown speed.
struct BrakingDescent {
  double v_down_ref_mps = 0.0;
  double a_up_ref_mps2 = 0.0;  ///< feed-forward: the profile's deceleration while on it
};

/// a_up_now_mps2: the deceleration the measured thrust gives now (T / m - g). Braking harder than the
/// profile, the engine's lag keeps braking for ~engine_lag_s after the command drops: the reference
/// is moved faster by that much speed, so the thrust comes down in time (without it a full-thrust
/// braking that meets the touchdown speed near the ground touched down at 0.37 m/s).
[[nodiscard]] inline BrakingDescent BrakingDescentReference(const BrakingDescentParams& p,
                                                            double height_m, double v_up_mps,
                                                            double mass_kg, double thrust_max_N,
                                                            double a_up_now_mps2) {
  BrakingDescent out;
  const double a_max = mass_kg > 0.0 ? thrust_max_N / mass_kg - p.gravity_mps2 : 0.0;
  const double a = std::min(p.decel_fraction * std::max(a_max, 0.0), p.decel_max_mps2);
  const double v_td = p.touchdown_speed_mps;
  const double v_prof =
      std::sqrt(v_td * v_td + 2.0 * a * std::max(height_m - p.flare_height_m, 0.0));
  const double v_down = -v_up_mps;
  if (v_down >= v_prof) {
    out.v_down_ref_mps = v_prof;
    out.a_up_ref_mps2 = v_prof > v_td ? a : 0.0;
  } else {
    out.v_down_ref_mps = std::max(v_down, v_td);
  }
  out.v_down_ref_mps += p.lead_fraction * std::max(a_up_now_mps2 - out.a_up_ref_mps2, 0.0) * p.engine_lag_s;
  return out;
}

}  // namespace fsvf::guidance
