// cannot_brake (issue 13): the braking model against closed forms, the monitor's edges and window.
#include "flight_sw/mvm/feasibility_monitor.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace fsvf::mvm {
namespace {

constexpr double kG = 9.80665;

// First-order lag from T0 towards Tmax (no rate limit), upright, constant mass:
//   a(t) = A - (A - A0) e^{-t/tau},  A = Tmax/m - g, A0 = T0/m - g
//   v(t) = v0 + A t - (A - A0) tau (1 - e^{-t/tau})
//   x(t) = v0 t + A t^2/2 - (A - A0) tau (t - tau (1 - e^{-t/tau}))   (up positive)
// The drop is -x(t*) where v(t*) = -v_end (bisection: v is increasing once a > 0).
double LagDropClosedForm(double m, double v0, double T0, double Tmax, double tau, double v_end) {
  const double A = Tmax / m - kG, A0 = T0 / m - kG;
  auto v = [&](double t) { return v0 + A * t - (A - A0) * tau * (1.0 - std::exp(-t / tau)); };
  auto x = [&](double t) {
    return v0 * t + 0.5 * A * t * t - (A - A0) * tau * (t - tau * (1.0 - std::exp(-t / tau)));
  };
  double lo = 0.0, hi = 200.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (v(mid) < -v_end ? lo : hi) = mid;
  }
  return -x(0.5 * (lo + hi));
}

}  // namespace

TEST_CASE("Braking drop: constant full thrust matches (v0^2 - v_end^2) / 2a", "[mvm][feasibility][check_case]") {
  BrakingModel bm;
  bm.gravity_mps2 = kG;
  bm.engine_tau_s = 0.0;  // no lag: the thrust is at T_max from the first step
  const double m = 60.0, T = 900.0, v0 = -8.0, v_end = 0.6;
  const double a = T / m - kG;
  const double expected = (v0 * v0 - v_end * v_end) / (2.0 * a);
  // Constant acceleration: the trapezoid rule and the in-step interpolation are exact.
  CHECK(BrakingDrop_m(bm, m, v0, T, T, v_end) == Approx(expected).margin(1e-9));
}

TEST_CASE("Ideal braking drop: the closed form equals the stepped model without lag", "[mvm][feasibility]") {
  BrakingModel bm;
  bm.gravity_mps2 = kG;
  bm.engine_tau_s = 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const double v0 : {-2.0, -8.0, -15.0}) {
    for (const double T : {620.0, 700.0, 900.0}) {
      INFO("v0 " << v0 << " T " << T);
      CHECK(IdealBrakingDrop_m(kG, 60.0, v0, T, 0.5) ==
            Approx(BrakingDrop_m(bm, 60.0, v0, T, T, 0.5)).margin(1e-9));
    }
  }
  CHECK(IdealBrakingDrop_m(kG, 60.0, -0.4, 700.0, 0.5) == 0.0);
  CHECK(IdealBrakingDrop_m(kG, 60.0, -5.0, 60.0 * kG, 0.5) == kInf);
  // Past 120 s of braking, as the stepped model: 0.001 m/s^2 from 5 m/s.
  CHECK(IdealBrakingDrop_m(kG, 60.0, -5.0, 60.0 * (kG + 1e-3), 0.6) == kInf);
  CHECK(BrakingDrop_m(bm, 60.0, -5.0, 60.0 * (kG + 1e-3), 60.0 * (kG + 1e-3), 0.6) == kInf);
}

TEST_CASE("Braking drop: first-order engine lag matches the closed form", "[mvm][feasibility][check_case]") {
  BrakingModel bm;
  bm.gravity_mps2 = kG;
  bm.engine_tau_s = 0.35;
  for (const double v0 : {-3.0, -6.0, -10.0}) {
    for (const double T0 : {300.0, 588.0, 700.0}) {
      const double m = 60.0, Tmax = 720.0, v_end = 0.6;
      const double expected = LagDropClosedForm(m, v0, T0, Tmax, bm.engine_tau_s, v_end);
      INFO("v0 " << v0 << " T0 " << T0 << " expected " << expected);
      // 5 ms trapezoid on a smooth v(t): error O(dt^2), well under a millimetre over these drops.
      CHECK(BrakingDrop_m(bm, m, v0, T0, Tmax, v_end) == Approx(expected).margin(1e-3));
    }
  }
}

TEST_CASE("Braking drop: a spool-rate limit ramps the thrust linearly", "[mvm][feasibility][check_case]") {
  BrakingModel bm;
  bm.gravity_mps2 = kG;
  bm.engine_tau_s = 1e-6;      // the lag is instant: only the rate limit shapes the thrust
  bm.thrust_rate_max_Nps = 200.0;
  const double m = 60.0, T0 = m * kG, Tmax = 800.0, v0 = -8.0, v_end = 0.6;
  // Ramp: a(t) = (R/m) t for t < t_r = (Tmax - T0)/R; then A = Tmax/m - g.
  const double R = bm.thrust_rate_max_Nps, t_r = (Tmax - T0) / R, A = Tmax / m - kG;
  const double v_r = v0 + 0.5 * (R / m) * t_r * t_r;
  REQUIRE(v_r < -v_end);  // the ramp ends before the speed is reached
  const double drop_ramp = -(v0 * t_r + (R / m) * t_r * t_r * t_r / 6.0);
  const double expected = drop_ramp + (v_r * v_r - v_end * v_end) / (2.0 * A);
  CHECK(BrakingDrop_m(bm, m, v0, T0, Tmax, v_end) == Approx(expected).margin(2e-3));
}

TEST_CASE("Braking drop: 0 when already slow, infinite without thrust above the weight",
          "[mvm][feasibility]") {
  BrakingModel bm;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  CHECK(BrakingDrop_m(bm, 60.0, -0.5, 600.0, 800.0, 0.6) == 0.0);
  CHECK(BrakingDrop_m(bm, 60.0, 2.0, 600.0, 800.0, 0.6) == 0.0);
  CHECK(BrakingDrop_m(bm, 60.0, -5.0, 600.0, 60.0 * bm.gravity_mps2, 0.6) == kInf);  // T = W
  CHECK(BrakingDrop_m(bm, 0.0, -5.0, 600.0, 800.0, 0.6) == kInf);
  CHECK(BrakingDrop_m(bm, 60.0, -5.0, 600.0, 800.0, 0.0) == kInf);
  // Barely above the weight: 0.001 m/s^2 takes far more than 120 s to brake 5 m/s.
  CHECK(BrakingDrop_m(bm, 60.0, -5.0, 600.0, 60.0 * (bm.gravity_mps2 + 1e-3), 0.6) == kInf);
  // Unknown measured thrust (<= 0) is taken as the weight: same as starting at the weight.
  CHECK(BrakingDrop_m(bm, 60.0, -5.0, 0.0, 800.0, 0.6) ==
        BrakingDrop_m(bm, 60.0, -5.0, 60.0 * bm.gravity_mps2, 800.0, 0.6));
}

namespace {
MonitorInput DescentInput(double height_m) {
  MonitorInput in;
  in.engine_running = true;
  in.mass_kg = 60.0;
  in.limits = {140.0, 700.0, 0.5};  // T_max/W = 1.19: above the hover margin
  in.in_flight = true;
  in.height_m = height_m;
  in.v_up_mps = -6.0;
  in.braking_judged = true;
  in.thrust_now_N = 400.0;
  in.braking.gravity_mps2 = kG;
  in.braking.engine_tau_s = 0.35;
  return in;
}
}  // namespace

TEST_CASE("cannot_brake: declared exactly when the braking drop exceeds the height, confirmed once",
          "[mvm][feasibility]") {
  fsw::MonitorParams p;
  p.cannot_brake_confirm_s = 0.03;
  FeasibilityMonitor mon(p, kG);
  mon.SetSoftSpeed(0.6);
  const MonitorInput base = DescentInput(0.0);
  const double drop = BrakingDrop_m(base.braking, base.mass_kg, base.v_up_mps, base.thrust_now_N,
                                    base.limits.thrust_max_N, 0.6);
  REQUIRE(std::isfinite(drop));
  MonitorInput in = base;
  in.height_m = drop;  // exactly reachable: strict >
  CHECK_FALSE(mon.CannotBrake(in));
  in.height_m = std::nextafter(drop, 0.0);
  CHECK(mon.CannotBrake(in));
  in.braking_judged = false;  // outside the window or not descending under guidance
  CHECK_FALSE(mon.CannotBrake(in));
  in.braking_judged = true;
  in.v_up_mps = 0.5;  // climbing
  CHECK_FALSE(mon.CannotBrake(in));

  // Persistence: confirmed 30 ms after it is first true, then never again.
  in = base;
  in.height_m = 0.5 * drop;
  Declared got = Declared::kNone;
  TimeNs t_got = -1;
  int declared = 0;
  for (int k = 0; k < 20; ++k) {
    in.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    const Declared d = mon.Update(in);
    if (d != Declared::kNone) {
      got = d;
      t_got = in.t_ns;
      ++declared;
    }
  }
  CHECK(declared == 1);
  CHECK(got == Declared::kCannotBrake);
  CHECK(t_got == 30 * kNsPerMs);
  CHECK(std::string(DeclaredName(got)) == "cannot_brake");
}

TEST_CASE("cannot_brake: a one-period blip is not declared; thrust below weight takes precedence",
          "[mvm][feasibility]") {
  fsw::MonitorParams p;
  p.cannot_brake_confirm_s = 0.03;
  p.confirm_s = 0.2;
  FeasibilityMonitor mon(p, kG);
  mon.SetSoftSpeed(0.6);
  MonitorInput in = DescentInput(1.0);
  in.t_ns = 0;
  CHECK(mon.Update(in) == Declared::kNone);  // true for one period ...
  in.t_ns = 10 * kNsPerMs;
  in.height_m = 100.0;                        // ... then not
  CHECK(mon.Update(in) == Declared::kNone);
  in.t_ns = 20 * kNsPerMs;
  in.height_m = 1.0;                          // true again: its confirmation restarts here
  CHECK(mon.Update(in) == Declared::kNone);
  in.t_ns = 40 * kNsPerMs;
  CHECK(mon.Update(in) == Declared::kNone);
  in.t_ns = 50 * kNsPerMs;
  CHECK(mon.Update(in) == Declared::kCannotBrake);

  // T_max below (1 + hover_margin) W: thrust_below_weight is the reason, not cannot_brake.
  FeasibilityMonitor weak(p, kG);
  weak.SetSoftSpeed(0.6);
  MonitorInput w = DescentInput(1.0);
  w.limits.thrust_max_N = 1.02 * 60.0 * kG;
  Declared got = Declared::kNone;
  for (int k = 0; k <= 30 && got == Declared::kNone; ++k) {
    w.t_ns = static_cast<TimeNs>(k) * 10 * kNsPerMs;
    got = weak.Update(w);
  }
  CHECK(got == Declared::kThrustBelowWeight);
}

}  // namespace fsvf::mvm
