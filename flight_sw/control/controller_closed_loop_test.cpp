// Closed-loop tests of the full control chain on the independent 6-DoF of control_test_sim.hpp
// (RK4 at 1 ms, controller at 100 Hz, engine and vane lags with rate limits unless stated).
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include <catch2/catch.hpp>

#include "common/math/rotation.hpp"
#include "flight_sw/test_support/dtv_sim_fixture.hpp"
#include "flight_sw/control/controller.hpp"
#include "flight_sw/control/disturbance_observer.hpp"
#include "flight_sw/control/lqr.hpp"

using namespace fsvf;
using namespace fsvf::control;
using testsim::RunClosedLoop;
using testsim::SimOptions;

namespace {
gnc::PositionReference Hold(const Vec3& r) {
  gnc::PositionReference ref;
  ref.r_I_m = r;
  return ref;
}
const Vec3 kStart(10.0, 0.0, 0.0);
}  // namespace

TEST_CASE("hover at trim holds position within 1 mm for 20 s", "[control][closed_loop]") {
  const VehicleParams p = testsim::DtvParams();
  Controller ctrl(p, ControlParams{});
  const auto log = RunClosedLoop(p, ctrl, SimOptions{}, testsim::HoverState(p, kStart), 20.0,
                                 [](double, const gnc::NavState&) { return Hold(kStart); });
  double max_err = 0.0, max_tilt = 0.0;
  for (const auto& smp : log) {
    max_err = std::max(max_err, (smp.s.r_I_m - kStart).norm());
    max_tilt = std::max(max_tilt, testsim::Tilt(smp.s.q_BI));
  }
  INFO("max error " << max_err << " m (fuel burn: mass and thrust ramp through the spool lag)");
  CHECK(max_err < 1e-3);
  CHECK(max_tilt < 1e-6);
  CHECK(log.back().s.mass_kg < p.mass.mass_wet_kg - 0.4);  // fuel was burnt, mass tracked
}

TEST_CASE("hover holds position after a thrust and rate disturbance", "[control][closed_loop]") {
  // Tolerance: within 0.4 m throughout (a 20 % thrust deficit through the 0.35 s spool lag and the
  // 600 N/s rate limit), 1 cm and 0.1 deg after 12 s.
  const VehicleParams p = testsim::DtvParams();
  Controller ctrl(p, ControlParams{});
  testsim::SimState s0 = testsim::HoverState(p, kStart);
  s0.thrust_N *= 0.8;                      // engine 20 % below hover
  s0.w_B_radps = Vec3(0.1, 0.1, -0.1);     // body rates
  const auto log = RunClosedLoop(p, ctrl, SimOptions{}, s0, 12.0, [](double, const gnc::NavState&) { return Hold(kStart); });
  double max_err = 0.0;
  for (const auto& smp : log) max_err = std::max(max_err, (smp.s.r_I_m - kStart).norm());
  const auto& end = log.back();
  INFO("max error " << max_err << " m, final " << (end.s.r_I_m - kStart).norm() << " m");
  CHECK(max_err < 0.4);
  CHECK(max_err > 1e-3);  // the disturbance did move it (the test can fail)
  CHECK((end.s.r_I_m - kStart).norm() < 0.01);
  CHECK(testsim::Tilt(end.s.q_BI) < 0.1 * kDegToRad);
  CHECK(end.s.w_B_radps.norm() < 1e-3);
}

TEST_CASE("10 m lateral step settles without exceeding the tilt limit", "[control][closed_loop]") {
  const VehicleParams p = testsim::DtvParams();
  const ControlParams cp;
  Controller ctrl(p, cp);
  const Vec3 target = kStart + Vec3(0.0, 10.0, 0.0);
  const auto log = RunClosedLoop(p, ctrl, SimOptions{}, testsim::HoverState(p, kStart), 15.0,
                                 [&](double, const gnc::NavState&) { return Hold(target); });
  double max_tilt = 0, max_tilt_cmd = 0, overshoot = 0, max_alt_dev = 0;
  bool saw_tilt_limit = false;
  for (const auto& smp : log) {
    max_tilt = std::max(max_tilt, testsim::Tilt(smp.s.q_BI));
    max_tilt_cmd = std::max(max_tilt_cmd, smp.u.tilt_cmd_rad);
    overshoot = std::max(overshoot, smp.s.r_I_m.y() - target.y());
    max_alt_dev = std::max(max_alt_dev, std::abs(smp.s.r_I_m.x() - target.x()));
    saw_tilt_limit = saw_tilt_limit || smp.u.tilt_limited;
  }
  INFO("max tilt " << max_tilt * kRadToDeg << " deg, overshoot " << overshoot << " m, altitude "
                   << max_alt_dev << " m");
  CHECK(saw_tilt_limit);
  CHECK(max_tilt_cmd <= cp.tilt_max_rad + 1e-12);
  CHECK(max_tilt <= cp.tilt_max_rad);
  CHECK(overshoot < 0.05);
  CHECK(max_alt_dev < 0.05);
  // Settled: within 5 cm from 8 s on, 1 cm at the end.
  for (const auto& smp : log) {
    if (smp.t_s >= 8.0) CHECK((smp.s.r_I_m - target).norm() < 0.05);
  }
  CHECK((log.back().s.r_I_m - target).norm() < 0.01);
}

TEST_CASE("a 60 m lateral error is closed at the closing-speed limit without overshoot",
          "[control][closed_loop]") {
  const VehicleParams p = testsim::DtvParams();
  const ControlParams cp;
  Controller ctrl(p, cp);
  const Vec3 target = kStart + Vec3(0.0, 60.0, 0.0);
  const auto log = RunClosedLoop(p, ctrl, SimOptions{}, testsim::HoverState(p, kStart), 25.0,
                                 [&](double, const gnc::NavState&) { return Hold(target); });
  double overshoot = 0, v_max = 0, max_tilt = 0;
  for (const auto& smp : log) {
    overshoot = std::max(overshoot, smp.s.r_I_m.y() - target.y());
    v_max = std::max(v_max, smp.s.v_I_mps.y());
    max_tilt = std::max(max_tilt, testsim::Tilt(smp.s.q_BI));
  }
  INFO("overshoot " << overshoot << " m, max speed " << v_max << " m/s, max tilt "
                    << max_tilt * kRadToDeg << " deg");
  CHECK(overshoot < 0.05);
  CHECK(v_max > 0.95 * cp.horizontal_closing_speed_max_mps);
  CHECK(v_max < 1.05 * cp.horizontal_closing_speed_max_mps);
  CHECK(max_tilt < cp.tilt_max_rad + 0.5 * kDegToRad);  // attitude transients beyond the cone
  CHECK((log.back().s.r_I_m - target).norm() < 0.05);
}

namespace {
// Linear model of the cascade, independent of the nonlinear chain: lateral error e, velocity v,
// tilt theta towards the axis, tilt rate w. v' = g theta (thrust = m g), J w' = k_a (theta_c - theta)
// - k_w w, theta_c = a_c / g with a_c = -(k_r e + k_v v) sampled and held every dt; RK4 at 1 ms.
// With an ideal attitude loop (inner = false) it is the double integrator the LQR was designed on.
std::vector<double> LinearCascade(const Eigen::RowVector2d& K, double k_a, double k_w, double J,
                                  double e0, int n, bool inner) {
  const double g = 9.80665, h = 1e-3;  // controller period 10 ms = 10 RK4 steps
  Eigen::Vector4d x(e0, 0.0, 0.0, 0.0);
  std::vector<double> e;
  for (int k = 0; k <= n; ++k) {
    e.push_back(x(0));
    const double a_c = -(K(0) * x(0) + K(1) * x(1));
    auto f = [&](const Eigen::Vector4d& y) {
      Eigen::Vector4d d;
      if (inner) {
        d << y(1), g * y(2), y(3), (k_a * (a_c / g - y(2)) - k_w * y(3)) / J;
      } else {
        d << y(1), a_c, 0.0, 0.0;
      }
      return d;
    };
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                            k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  return e;
}
}  // namespace

TEST_CASE("small lateral step follows the LQR closed-loop prediction of the linear model",
          "[control][closed_loop]") {
  // Reference 1: the ZOH double integrator with the controller's gain, x+ = (A - B K) x (the LQR
  // design model; the attitude loop, bandwidth ~7 rad/s, makes the 6-DoF lag it by ~0.15 s).
  // Reference 2: the linear cascade with the attitude loop (LinearCascade), which must match closely.
  const VehicleParams p = testsim::DtvParams();
  const Controller ctrl(p, ControlParams{});
  const Eigen::RowVector2d K = ctrl.Position().GainHorizontal();
  const double k_a = ctrl.Attitude().Gains()(1, 0), k_w = ctrl.Attitude().Gains()(1, 1);
  const auto di = DiscretizeDoubleIntegrator(0.01, 1.0);
  const Eigen::Matrix2d Acl = di.A - di.B * K;
  const double step_m = 1.0;
  const int n = 1000;
  const std::vector<double> cascade = LinearCascade(K, k_a, k_w, 8.0, -step_m, n, true);
  const std::vector<double> cascade_lo = LinearCascade(0.8 * K, k_a, k_w, 8.0, -step_m, n, true);
  const std::vector<double> cascade_hi = LinearCascade(1.25 * K, k_a, k_w, 8.0, -step_m, n, true);
  const std::vector<double> di_rk4 = LinearCascade(K, k_a, k_w, 8.0, -step_m, n, false);
  for (const bool lags : {false, true}) {
    SimOptions o;
    o.actuator_lags = lags;
    const Vec3 target = kStart + Vec3(0.0, 0.0, step_m);
    Controller live(p, ControlParams{});  // a fresh observer per run (hover: it stays at zero)
    const auto log = RunClosedLoop(p, live, o, testsim::HoverState(p, kStart), n * 0.01,
                                   [&](double, const gnc::NavState&) { return Hold(target); });
    REQUIRE(log.size() == cascade.size());
    Eigen::Vector2d x(-step_m, 0.0);  // error coordinates: position - target
    double dev_di = 0, dev_cascade = 0, dev_lo = 0, dev_hi = 0, dev_di_rk4 = 0, max_move = 0;
    for (std::size_t k = 0; k < log.size(); ++k) {
      const double e_sim = log[k].s.r_I_m.z() - target.z();
      dev_di = std::max(dev_di, std::abs(e_sim - x(0)));
      dev_di_rk4 = std::max(dev_di_rk4, std::abs(di_rk4[k] - x(0)));
      dev_cascade = std::max(dev_cascade, std::abs(e_sim - cascade[k]));
      dev_lo = std::max(dev_lo, std::abs(e_sim - cascade_lo[k]));
      dev_hi = std::max(dev_hi, std::abs(e_sim - cascade_hi[k]));
      max_move = std::max(max_move, std::abs(x(0) + step_m));
      REQUIRE_FALSE(log[k].u.tilt_limited);
      x = Acl * x;
    }
    INFO("actuator lags " << lags << ": max deviation from the DI/LQR prediction " << dev_di
                          << " m, from the linear cascade " << dev_cascade << " m (0.8 K: "
                          << dev_lo << ", 1.25 K: " << dev_hi << ")");
    CHECK(max_move > 0.99 * step_m);
    CHECK(dev_di_rk4 < 1e-9);             // the two linear integrations agree
    CHECK(dev_di < 0.08 * step_m);
    CHECK(dev_cascade < 0.02 * step_m);
    // The comparison discriminates: a 20 % gain error would be caught.
    CHECK(dev_lo > 0.03 * step_m);
    CHECK(dev_hi > 0.03 * step_m);
  }
}

TEST_CASE("attitude recovers from a 10 deg initial tilt", "[control][closed_loop]") {
  const VehicleParams p = testsim::DtvParams();
  Controller ctrl(p, ControlParams{});
  testsim::SimState s0 = testsim::HoverState(p, kStart);
  s0.q_BI = QuatFromAxisAngle(Vec3(0.0, 1.0, -1.0), 10.0 * kDegToRad);
  const auto log = RunClosedLoop(p, ctrl, SimOptions{}, s0, 8.0, [](double, const gnc::NavState&) { return Hold(kStart); });
  double max_err = 0.0;
  for (const auto& smp : log) {
    max_err = std::max(max_err, (smp.s.r_I_m - kStart).norm());
    if (smp.t_s >= 1.5) CHECK(testsim::Tilt(smp.s.q_BI) < 1.5 * kDegToRad);
    if (smp.t_s >= 4.0) CHECK(testsim::Tilt(smp.s.q_BI) < 0.2 * kDegToRad);
  }
  INFO("max position error " << max_err << " m");
  CHECK(testsim::Tilt(log.front().s.q_BI) == Approx(10.0 * kDegToRad).epsilon(1e-9));
  CHECK(max_err < 0.5);
  // Roll (about the thrust axis) also back to zero: body y stays horizontal-consistent.
  const Vec3 y_I = testsim::BodyToInertial(log.back().s.q_BI, Vec3::UnitY());
  CHECK(std::abs(y_I.x()) < 0.01);
  CHECK(std::abs(y_I.z()) < 0.01);
}

TEST_CASE("drag feed-forward removes the steady-state error in a 5 m/s wind",
          "[control][closed_loop]") {
  const VehicleParams p = testsim::DtvParams();
  SimOptions o;
  o.wind_I_mps = Vec3(0.0, 5.0, 0.0);  // blowing towards East
  auto steady_error = [&](bool feedforward) -> Vec3 {
    ControlParams cp;
    cp.drag_feedforward = feedforward;
    cp.aero_moment_feedforward = feedforward;
    Controller ctrl(p, cp);
    const auto log = RunClosedLoop(p, ctrl, o, testsim::HoverState(p, kStart), 20.0,
                                   [](double, const gnc::NavState&) { return Hold(kStart); }, o.wind_I_mps);
    return log.back().s.r_I_m - kStart;
  };
  const Vec3 e_ff = steady_error(true);
  const Vec3 e_no = steady_error(false);
  // Without feed-forward the LQR settles where k_r e = D/m. Drag of an upright vehicle in a 5 m/s
  // cross wind: 1/2 rho CdA_lat v^2 + k T v with T ~ m g.
  const Controller ctrl(p, ControlParams{});
  const double T = p.mass.mass_wet_kg * 9.80665;
  const double drag_N = 0.5 * 1.225 * 0.45 * 25.0 + T / 450.0 * 5.0;
  // Plus, without the moment feed-forward, the drag moment M = l_P D_aero is held by a vane
  // deflection (jet side force M / l_T) and a steady attitude error M / k_angle (thrust T M / k_angle).
  const double moment_Nm = 0.1 * drag_N;  // aero and ram drag act at the CoP
  const double side_N = moment_Nm / 0.6 + T * moment_Nm / ctrl.Attitude().Gains()(2, 0);
  const double e_pred =
      (drag_N + side_N) / (p.mass.mass_wet_kg * ctrl.Position().GainHorizontal()(0));
  INFO("steady error with ff " << e_ff.transpose() << ", without " << e_no.transpose()
                               << ", predicted without " << e_pred);
  CHECK(e_no.y() == Approx(e_pred).epsilon(0.03));
  CHECK(e_no.y() > 0.1);
  CHECK(e_ff.norm() < 0.005);
}

TEST_CASE("commands stay within the engine limits, also after a propulsion fault",
          "[control][closed_loop]") {
  const VehicleParams p = testsim::DtvParams();
  const Controller ctrl(p, ControlParams{});
  gnc::NavState nav;
  nav.r_I_m = kStart;
  nav.mass_kg = 61.6;
  nav.thrust_N = 600;
  const gnc::EngineLimits fault{300.0, 700.0, 10.0 * kDegToRad};
  for (const double dy : {0.0, 5.0, 50.0, -80.0}) {
    for (const double dup : {-20.0, 0.0, 30.0}) {
      nav.q_BI = QuatFromAxisAngle(Vec3(0, 1, 0.3), 0.3);
      nav.w_B_radps = Vec3(0.5, -1.0, 2.0);
      const ControlOutput u = ctrl.Step(Hold(kStart + Vec3(dup, dy, 0)), nav, fault);
      CHECK(u.thrust_cmd_N >= 300.0);
      CHECK(u.thrust_cmd_N <= 700.0);
      CHECK(std::abs(u.vane_pitch_rad) <= fault.vane_max_rad + 1e-12);
      CHECK(std::abs(u.vane_yaw_rad) <= fault.vane_max_rad + 1e-12);
      CHECK(std::abs(u.vane_roll_rad) <= fault.vane_max_rad + 1e-12);
      CHECK(u.force_des_I_N.norm() <= 700.0 * (1 + 1e-12));
      CHECK(u.tilt_cmd_rad <= ctrl.Params().tilt_max_rad + 1e-12);
      CHECK(u.saturated);
    }
  }
}

TEST_CASE("non-finite inputs give a finite safe command and a status flag, never an exception",
          "[control][robustness]") {
  const VehicleParams p = testsim::DtvParams();
  const Controller ctrl(p, ControlParams{});
  const gnc::EngineLimits lim{130.0, 900.0, 30.0 * kDegToRad};
  gnc::NavState nav;
  nav.r_I_m = kStart;
  nav.mass_kg = 61.6;
  const double nan = std::nan("");
  for (int which = 0; which < 4; ++which) {
    gnc::NavState n = nav;
    gnc::PositionReference ref = Hold(kStart);
    gnc::EngineLimits l = lim;
    if (which == 0) n.r_I_m.y() = nan;
    if (which == 1) n.q_BI = Quat(nan, 0, 0, 0);
    if (which == 2) ref.v_I_mps.z() = std::numeric_limits<double>::infinity();
    if (which == 3) l.vane_max_rad = nan;
    ControlOutput u;
    REQUIRE_NOTHROW(u = ctrl.Step(ref, n, l));
    CHECK(u.invalid_input);
    CHECK(std::isfinite(u.thrust_cmd_N));
    CHECK(u.thrust_cmd_N == Approx(61.6 * 9.80665));
    CHECK(u.vane_pitch_rad == 0.0);
    CHECK(u.vane_yaw_rad == 0.0);
    CHECK(u.vane_roll_rad == 0.0);
  }
  CHECK_FALSE(ctrl.Step(Hold(kStart), nav, lim).invalid_input);
}

TEST_CASE("sensor frame conversion keeps every field", "[control]") {
  msg::SensorFrame f;
  f.t_ns = 123456789;
  f.r_I_m[0] = 1; f.r_I_m[1] = 2; f.r_I_m[2] = 3;
  f.v_I_mps[0] = 4; f.v_I_mps[1] = 5; f.v_I_mps[2] = 6;
  f.q_BI[0] = 0.5; f.q_BI[1] = 0.5; f.q_BI[2] = -0.5; f.q_BI[3] = 0.5;
  f.w_B_radps[0] = 7; f.w_B_radps[1] = 8; f.w_B_radps[2] = 9;
  f.mass_kg = 60.5;
  f.thrust_N = 612.0;
  f.thrust_min_N = 300.0;
  f.thrust_max_N = 700.0;
  f.vane_max_rad = 0.17;
  const gnc::NavState n = gnc::FromSensorFrame(f);
  CHECK(n.t_ns == 123456789);
  CHECK(n.r_I_m == Vec3(1, 2, 3));
  CHECK(n.v_I_mps == Vec3(4, 5, 6));
  CHECK(n.q_BI == Quat(0.5, 0.5, -0.5, 0.5));
  CHECK(n.w_B_radps == Vec3(7, 8, 9));
  CHECK(n.mass_kg == 60.5);
  CHECK(n.thrust_N == 612.0);
  const gnc::EngineLimits l = gnc::LimitsFromSensorFrame(f);
  CHECK(l.thrust_min_N == 300.0);
  CHECK(l.thrust_max_N == 700.0);
  CHECK(l.vane_max_rad == 0.17);
}

TEST_CASE("a constant disturbance force leaves no steady-state error with the observer",
          "[control][closed_loop][disturbance]") {
  // 20 N towards East and 15 N down (a wind not passed in, a mass error): without the observer the
  // LQR settles where m k_r e = F (per axis, the analytic prediction); with it, e -> 0.
  const VehicleParams p = testsim::DtvParams();
  const Vec3 force_I_N(-15.0, 20.0, 0.0);
  auto steady_error = [&](bool observer) {
    ControlParams cp;
    cp.disturbance_observer.enabled = observer;
    Controller ctrl(p, cp);
    ctrl.ResetDisturbanceEstimate(/*airborne=*/true);
    SimOptions o;
    o.disturbance_force_I_N = force_I_N;  // the fixture's truth model adds F / m to dv
    const auto log = RunClosedLoop(p, ctrl, o, testsim::HoverState(p, kStart), 25.0,
                                   [](double, const gnc::NavState&) { return Hold(kStart); });
    return std::pair<Vec3, Vec3>(log.back().s.r_I_m - kStart, ctrl.DisturbanceEstimate().d_I_mps2);
  };
  const auto [e_on, d_on] = steady_error(true);
  const auto [e_off, d_off] = steady_error(false);
  const Controller ref(p, ControlParams{});
  const double m = p.mass.mass_wet_kg - 0.15;  // ~25 s of fuel burn at hover (alpha m g t)
  const double e_up_pred = force_I_N.x() / (m * ref.Position().GainVertical()(0));
  const double e_east_pred = force_I_N.y() / (m * ref.Position().GainHorizontal()(0));
  INFO("steady error with observer " << e_on.transpose() << " (estimate " << d_on.transpose()
                                     << " m/s^2), without " << e_off.transpose()
                                     << ", predicted without [" << e_up_pred << ", "
                                     << e_east_pred << "]");
  CHECK(e_off.x() == Approx(e_up_pred).epsilon(0.03));
  CHECK(e_off.y() == Approx(e_east_pred).epsilon(0.03));
  CHECK(std::abs(e_off.y()) > 0.3);
  CHECK(e_on.norm() < 0.005);
  CHECK(d_on.x() == Approx(force_I_N.x() / m).epsilon(0.05));
  CHECK(d_on.y() == Approx(force_I_N.y() / m).epsilon(0.05));
  CHECK(d_off.norm() == 0.0);
}

TEST_CASE("the observer's gain puts its poles at the Butterworth pair of the bandwidth",
          "[control][disturbance]") {
  // Error dynamics of the a priori estimate: e+ = A (I - M C) e. Continuous equivalent s = ln z / dt
  // must be omega e^{+-j 3 pi / 4} (omega^4 = q / r of the continuous Kalman filter).
  for (const double w : {0.5, 1.0, 2.0}) {
    DisturbanceObserverParams op;
    op.bandwidth_radps = w;
    const double dt = 0.01;
    const DisturbanceObserver obs(op, dt);
    Eigen::Matrix2d A;
    A << 1.0, dt, 0.0, 1.0;
    const Eigen::RowVector2d C(1.0, 0.0);
    const Eigen::Matrix2d F = A * (Eigen::Matrix2d::Identity() - obs.FilterGain() * C);
    const Eigen::Vector2cd z = F.eigenvalues();
    for (int i = 0; i < 2; ++i) {
      const std::complex<double> s = std::log(z(i)) / dt;
      INFO("omega " << w << ": pole " << s);
      CHECK(std::abs(s) == Approx(w).epsilon(0.02));
      CHECK(std::abs(std::arg(s)) == Approx(0.75 * kPi).epsilon(0.02));
    }
  }
}

TEST_CASE("one observer update: velocity by the gain's first component, disturbance by its second",
          "[control][disturbance]") {
  // The pole test above checks FilterGain(); this checks that Correct and Predict use it, component
  // by component, on every axis: x+ = x- + M (y - v-), then v = v + dt (a + d).
  DisturbanceObserverParams op;
  const double dt = 0.01;
  const DisturbanceObserver obs(op, dt);
  const Eigen::Vector2d& m = obs.FilterGain();
  REQUIRE(m(0) > 0.0);
  REQUIRE(m(1) > 0.0);
  REQUIRE(std::abs(m(0) - m(1)) > 1e-3 * m(0));  // distinct: a swapped component would show
  DisturbanceObserverState s;
  s.started = true;
  s.airborne = true;
  s.t_last_ns = SecondsToNs(1.0);
  s.v_I_mps = Vec3(1.0, 2.0, -3.0);
  s.d_I_mps2 = Vec3(0.1, -0.2, 0.3);
  const Vec3 y(1.5, 1.0, -2.8);  // innovation (0.5, -1.0, 0.2)
  const DisturbanceObserverState c = obs.Correct(s, SecondsToNs(1.01), Vec3(10.0, 0.0, 0.0), y);
  for (int i = 0; i < 3; ++i) {
    const double e = y(i) - s.v_I_mps(i);
    CHECK(c.v_I_mps(i) == Approx(s.v_I_mps(i) + m(0) * e).epsilon(1e-12));
    CHECK(c.d_I_mps2(i) == Approx(s.d_I_mps2(i) + m(1) * e).epsilon(1e-12));
  }
  const Vec3 a(0.5, -1.0, 2.0);
  const DisturbanceObserverState p = obs.Predict(c, a);
  for (int i = 0; i < 3; ++i) {
    CHECK(p.v_I_mps(i) == Approx(c.v_I_mps(i) + dt * (a(i) + c.d_I_mps2(i))).epsilon(1e-12));
  }
  CHECK(p.d_I_mps2 == c.d_I_mps2);  // the disturbance is a random walk: the prediction keeps it
}

TEST_CASE("the observer waits for liftoff, is bounded and restarts after a gap",
          "[control][disturbance]") {
  DisturbanceObserverParams op;  // liftoff 0.5 m, bounds 4 / 3 m/s^2
  const DisturbanceObserver obs(op, 0.01);
  DisturbanceObserverState s;
  TimeNs t = 0;
  // On the pad with thrust below weight: the model says -5 m/s^2, the vehicle does not move.
  for (int k = 0; k < 500; ++k, t += SecondsToNs(0.01)) {
    s = obs.Correct(s, t, Vec3(0.0, 0.0, 0.0), Vec3::Zero());
    s = obs.Predict(s, Vec3(-5.0, 0.0, 0.0));
  }
  CHECK_FALSE(s.airborne);
  CHECK(s.d_I_mps2 == Vec3::Zero());
  // Airborne with an unexplained 10 m/s^2 sideways and 10 m/s^2 up: the estimate saturates at the
  // bounds (horizontal on the norm) and stays there (no growth beyond).
  s = obs.Correct(s, t, Vec3(0.6, 0.0, 0.0), Vec3::Zero());
  REQUIRE(s.airborne);
  Vec3 v = Vec3::Zero();
  for (int k = 0; k < 3000; ++k) {
    t += SecondsToNs(0.01);
    v += 0.01 * Vec3(10.0, 6.0, 8.0);
    s = obs.Predict(s, Vec3::Zero());
    s = obs.Correct(s, t, Vec3(1.0, 0.0, 0.0), v);
  }
  CHECK(s.d_I_mps2.x() == Approx(op.max_vertical_mps2));
  CHECK(std::hypot(s.d_I_mps2.y(), s.d_I_mps2.z()) == Approx(op.max_horizontal_mps2));
  // Less than a second missing in flight: estimate kept. More: restart, on the ground.
  DisturbanceObserverState late = obs.Correct(s, t + SecondsToNs(0.5), Vec3(1.0, 0.0, 0.0), v);
  CHECK(late.airborne);
  CHECK(late.d_I_mps2 == s.d_I_mps2);
  late = obs.Correct(s, t + SecondsToNs(2.0), Vec3(1.0, 0.0, 0.0), v);
  CHECK_FALSE(late.airborne);
  CHECK(late.d_I_mps2 == Vec3::Zero());
}

TEST_CASE("the gyroscopic term cancels w x Jw: rates on two axes", "[control][attitude]") {
  // Roll and pitch rates, no attitude error, no yaw rate: the only yaw torque is the cancellation
  // of the plant's -w x (J w), i.e. +(J_y - J_x) w_x w_y (hand-computed: (8 - 1.2) * 0.6 * 0.4).
  const VehicleParams p = testsim::DtvParams();
  Controller ctrl(p, ControlParams{});
  gnc::NavState nav;
  nav.q_BI = QuatFromAxisAngle(Vec3(0.0, 1.0, 0.0), 0.05);
  nav.w_B_radps = Vec3(0.6, 0.4, 0.0);
  const Vec3 tau = ctrl.Attitude().Step(nav.q_BI, nav, Vec3::Zero());
  CHECK(tau.z() == Approx(6.8 * 0.6 * 0.4).epsilon(1e-12));
  CHECK(tau.x() == Approx(-ctrl.Attitude().Gains()(0, 1) * 0.6).epsilon(1e-12));

  // Closed loop (instant actuators): the axes stay decoupled, so the yaw rate stays at zero while
  // the roll and pitch rates decay; with the term's sign flipped the yaw axis sees twice the
  // coupling and picks up 0.008 rad/s (measured on that mutant; 0.001 rad/s with the right sign).
  SimOptions o;
  o.actuator_lags = false;
  testsim::SimState s0 = testsim::HoverState(p, kStart);
  s0.w_B_radps = nav.w_B_radps;
  const auto log = RunClosedLoop(p, ctrl, o, s0, 3.0,
                                 [](double, const gnc::NavState&) { return Hold(kStart); });
  double max_wz = 0.0;
  for (const auto& smp : log) max_wz = std::max(max_wz, std::abs(smp.s.w_B_radps.z()));
  INFO("max |w_z| " << max_wz << " rad/s");
  CHECK(max_wz < 0.005);
  CHECK(log.back().s.w_B_radps.norm() < 0.01);
}

TEST_CASE("touchdown tilt cap: floor, height ramp, offset ramp, none when not landing",
          "[control][touchdown]") {
  const TouchdownAttitudeParams t;  // 3.5 deg at <= 0.3 m, +15 deg/m above, +10 deg/m beyond 0.6 m
  CHECK(std::isinf(TouchdownTiltCap(t, std::nullopt, 0.0)));
  CHECK(TouchdownTiltCap(t, 0.3, 0.0) == Approx(3.5 * kDegToRad).epsilon(1e-12));
  CHECK(TouchdownTiltCap(t, -0.2, 0.0) == Approx(3.5 * kDegToRad).epsilon(1e-12));
  CHECK(TouchdownTiltCap(t, 0.7, 0.3) == Approx((3.5 + 0.4 * 15.0) * kDegToRad).epsilon(1e-12));
  CHECK(TouchdownTiltCap(t, 0.0, 1.1) == Approx((3.5 + 0.5 * 10.0) * kDegToRad).epsilon(1e-12));
  TouchdownAttitudeParams off = t;
  off.enabled = false;
  CHECK(std::isinf(TouchdownTiltCap(off, 0.0, 0.0)));
}

TEST_CASE("landing in a 13 m/s cross wind touches down upright with the touchdown cap",
          "[control][closed_loop][touchdown]") {
  // Hover 3 m over the pad in a steady 13 m/s East wind the controller is not told of (the
  // observer estimates it: 10 s), then descend at 0.5 m/s. Holding position in that wind needs a
  // body tilt of ~6 deg (drag); with the touchdown attitude the body tilt at touchdown is the cap's
  // floor (3.5 deg, + 0.3 deg for the attitude loop's lag) at the cost of a drift in the last
  // ~0.5 m. Without the height (not landing) the vehicle leans into the wind to the ground.
  const VehicleParams p = testsim::DtvParams();
  SimOptions o;
  o.wind_I_mps = Vec3(0.0, 13.0, 0.0);
  const Vec3 pad_I_m(0.0, 0.0, 0.0);
  auto ref_fn = [&](double t, const gnc::NavState& nav) {
    gnc::PositionReference ref;
    ref.r_I_m = pad_I_m + Vec3(3.0, 0.0, 0.0);
    if (t >= 10.0) {
      ref.r_I_m.x() = nav.r_I_m.x();
      ref.v_I_mps = Vec3(-0.5, 0.0, 0.0);
    }
    return ref;
  };
  struct Touchdown {
    double tilt_rad, error_m, vz_mps;
  };
  auto land = [&](bool told_height) {
    Controller ctrl(p, ControlParams{});
    ctrl.ResetDisturbanceEstimate(/*airborne=*/true);
    const auto log = RunClosedLoop(
        p, ctrl, o, testsim::HoverState(p, pad_I_m + Vec3(3.0, 0.0, 0.0)), 17.0, ref_fn,
        Vec3::Zero(), told_height ? std::optional<double>(pad_I_m.x()) : std::nullopt);
    const auto it = std::find_if(log.begin(), log.end(),
                                 [](const testsim::Sample& s) { return s.s.r_I_m.x() <= 0.0; });
    REQUIRE(it != log.end());
    return Touchdown{testsim::Tilt(it->s.q_BI), std::hypot(it->s.r_I_m.y(), it->s.r_I_m.z()),
                     it->s.v_I_mps.x()};
  };
  const Touchdown capped = land(true);
  const Touchdown leaning = land(false);
  INFO("touchdown with the cap: tilt " << capped.tilt_rad * kRadToDeg << " deg, error "
                                       << capped.error_m << " m, vz " << capped.vz_mps
                                       << "; without: tilt " << leaning.tilt_rad * kRadToDeg
                                       << " deg, error " << leaning.error_m << " m");
  CHECK(leaning.tilt_rad > 5.0 * kDegToRad);  // the case needs the cap (the test can fail)
  CHECK(capped.tilt_rad < 3.8 * kDegToRad);
  CHECK(capped.error_m < 0.3);
  CHECK(capped.vz_mps == Approx(-0.5).margin(0.05));
}

TEST_CASE("a hidden 5 % thrust loss: the thrust gain estimate keeps the descent rate",
          "[control][closed_loop][disturbance]") {
  // Produced = 0.95 x commanded, the measurement shows the produced thrust: the observer's model
  // (driven by the measured thrust) explains the acceleration and sees no disturbance, so without
  // the gain estimate the velocity-only vertical loop settles at k_v dv = 0.05 g, dv ~ 0.2 m/s (the
  // FES figure: 0.72 m/s at touchdown). Hover 10 s, then descend at 0.5 m/s for 6 s.
  const VehicleParams p = testsim::DtvParams();
  SimOptions o;
  o.thrust_efficiency = 0.95;
  auto ref_fn = [](double t, const gnc::NavState& nav) {
    gnc::PositionReference ref;
    ref.r_I_m = kStart;
    if (t >= 10.0) {
      ref.r_I_m.x() = nav.r_I_m.x();
      ref.v_I_mps = Vec3(-0.5, 0.0, 0.0);
    }
    return ref;
  };
  auto descent = [&](double gain_time_constant_s) {
    ControlParams cp;
    cp.disturbance_observer.thrust_gain_time_constant_s = gain_time_constant_s;
    Controller ctrl(p, cp);
    ctrl.ResetDisturbanceEstimate(/*airborne=*/true);
    const auto log = RunClosedLoop(p, ctrl, o, testsim::HoverState(p, kStart), 16.0, ref_fn);
    return std::pair<double, double>(log.back().s.v_I_mps.x(), ctrl.ThrustGainEstimate().gain);
  };
  const auto [vz_gain, gain] = descent(2.0);
  const auto [vz_none, gain_none] = descent(0.0);
  const Controller ref(p, ControlParams{});
  const double dv_pred = 0.05 * 9.80665 / ref.Position().GainVertical()(1);  // k_v dv = 0.05 g
  INFO("descent rate with the gain estimate " << vz_gain << " m/s (gain " << gain
                                              << "), without " << vz_none << " m/s, predicted "
                                              << -0.5 - dv_pred);
  CHECK(vz_none == Approx(-0.5 - dv_pred).epsilon(0.1));  // the loss is there (test can fail)
  CHECK(gain_none == 1.0);
  CHECK(gain == Approx(0.95).epsilon(0.005));
  CHECK(vz_gain == Approx(-0.5).margin(0.01));
}
