// The braking descent's speed profile (issue 13): hand-computed values.
#include "flight_sw/guidance/takeoff_landing/braking_descent.hpp"

#include <catch2/catch.hpp>

#include <cmath>

namespace fsvf::guidance {

namespace {
// g = 10, m = 50, T_max = 600: a_max = 2 m/s^2, 0.6 of it = 1.2 (below decel_max 1.5).
BrakingDescentParams Params() {
  BrakingDescentParams p;
  p.touchdown_speed_mps = 0.5;
  p.decel_fraction = 0.6;
  p.decel_max_mps2 = 1.5;
  p.flare_height_m = 0.7;
  p.engine_lag_s = 0.4;
  p.lead_fraction = 0.5;
  p.gravity_mps2 = 10.0;
  return p;
}
}  // namespace

TEST_CASE("Braking descent: on the profile v^2 = v_td^2 + 2 a (h - h_flare)", "[guidance][braking]") {
  const BrakingDescentParams p = Params();
  // h = 10.7 m: v_prof = sqrt(0.25 + 2 * 1.2 * 10) = sqrt(24.25).
  const double v_prof = std::sqrt(24.25);
  // Faster than the profile, braking at the profile's deceleration (no lead): track the profile.
  BrakingDescent b = BrakingDescentReference(p, 10.7, -8.0, 50.0, 600.0, 1.2);
  CHECK(b.v_down_ref_mps == Approx(v_prof).epsilon(1e-12));
  CHECK(b.a_up_ref_mps2 == Approx(1.2).epsilon(1e-12));
  // The deceleration is capped at decel_max: T_max = 800 -> a_max 6, 0.6 x 6 = 3.6 -> 1.5.
  b = BrakingDescentReference(p, 10.7, -8.0, 50.0, 800.0, 1.5);
  CHECK(b.v_down_ref_mps == Approx(std::sqrt(0.25 + 2.0 * 1.5 * 10.0)).epsilon(1e-12));
  CHECK(b.a_up_ref_mps2 == Approx(1.5).epsilon(1e-12));
}

TEST_CASE("Braking descent: slower than the profile keeps its speed, never below touchdown speed",
          "[guidance][braking]") {
  const BrakingDescentParams p = Params();
  BrakingDescent b = BrakingDescentReference(p, 10.7, -2.0, 50.0, 600.0, 0.0);
  CHECK(b.v_down_ref_mps == 2.0);
  CHECK(b.a_up_ref_mps2 == 0.0);
  b = BrakingDescentReference(p, 10.7, -0.1, 50.0, 600.0, 0.0);
  CHECK(b.v_down_ref_mps == 0.5);
  // Within the flare height: the touchdown speed to the ground.
  b = BrakingDescentReference(p, 0.3, -0.8, 50.0, 600.0, 0.0);
  CHECK(b.v_down_ref_mps == Approx(0.5).epsilon(1e-12));
  CHECK(b.a_up_ref_mps2 == 0.0);
}

TEST_CASE("Braking descent: braking harder than the profile leads the reference by the engine lag",
          "[guidance][braking]") {
  const BrakingDescentParams p = Params();
  // On the profile (a_ref 1.2) while the thrust gives 3.2 m/s^2: lead 0.5 x 2.0 x 0.4 = 0.4 m/s.
  const BrakingDescent b = BrakingDescentReference(p, 10.7, -8.0, 50.0, 600.0, 3.2);
  CHECK(b.v_down_ref_mps == Approx(std::sqrt(24.25) + 0.4).epsilon(1e-12));
  // Braking less than the profile asks: no lead.
  CHECK(BrakingDescentReference(p, 10.7, -8.0, 50.0, 600.0, 0.5).v_down_ref_mps ==
        Approx(std::sqrt(24.25)).epsilon(1e-12));
  // No thrust margin (T_max <= m g): the profile is the touchdown speed (a = 0).
  CHECK(BrakingDescentReference(p, 10.7, -8.0, 50.0, 400.0, 0.0).v_down_ref_mps ==
        Approx(0.5).epsilon(1e-12));
}

}  // namespace fsvf::guidance
