#include "flight_sw/control/allocation.hpp"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "common/math/rotation.hpp"
#include "flight_sw/test_support/dtv_sim_fixture.hpp"
#include "flight_sw/control/controller.hpp"

using namespace fsvf;
using namespace fsvf::control;

namespace {
// Torque of the independent test model (own cross product of the lever arm with the jet force).
Vec3 ModelTorque(const VehicleParams& p, double T, double dp, double dy, double dr) {
  const testsim::Sim sim(p, {});
  return sim.GrossJetTorque_B(T, dp, dy, dr);
}
const gnc::EngineLimits kLimits{130.0, 900.0, 30.0 * kDegToRad};
}  // namespace

TEST_CASE("small positive vane deflections give the torque signs of the geometry",
          "[control][allocation]") {
  const VehicleParams p = testsim::DtvParams();
  const double T = 600.0, d = 1.0 * kDegToRad;
  const double loss = 1.0 - 0.05 * (d * d) / std::pow(30.0 * kDegToRad, 2);  // vane drag, eq. 18
  // Jet rotated about +y_B: force gets a -z_B component at the tail (-l_T x_B): torque about -y_B.
  const Vec3 tp = VaneTorque_B(p, T, d, 0.0, 0.0);
  CHECK(tp.y() < 0.0);
  CHECK(tp.y() == Approx(-0.6 * T * loss * std::sin(d)).epsilon(1e-12));
  CHECK(std::abs(tp.x()) + std::abs(tp.z()) < 1e-12);
  // Jet rotated about +z_B: force gets +y_B at the tail: torque about -z_B.
  const Vec3 ty = VaneTorque_B(p, T, 0.0, d, 0.0);
  CHECK(ty.z() < 0.0);
  CHECK(ty.z() == Approx(-0.6 * T * loss * std::sin(d)).epsilon(1e-12));
  // Differential vanes: positive roll torque.
  const Vec3 tr = VaneTorque_B(p, T, 0.0, 0.0, d);
  CHECK(tr.x() == Approx(0.05 * T * d).epsilon(1e-12));
  // Same signs from the independent model.
  CHECK((ModelTorque(p, T, d, 0, 0) - tp).norm() < 1e-12);
  CHECK((ModelTorque(p, T, 0, d, 0) - ty).norm() < 1e-12);
  CHECK((ModelTorque(p, T, 0, 0, d) - tr).norm() < 1e-12);
}

TEST_CASE("the attitude controller's torque, allocated, rotates the vehicle back upright",
          "[control][allocation]") {
  // A vehicle tilted by +5 deg about y_B must get a torque about -y_B, delivered by dp > 0, and about
  // -z_B for a +z tilt (dy > 0); the model's torque from those deflections has the expected sign.
  const VehicleParams p = testsim::DtvParams();
  const Controller ctrl(p, ControlParams{});
  for (int axis = 1; axis <= 2; ++axis) {
    Vec3 ax = Vec3::Zero();
    ax(axis) = 1.0;
    gnc::NavState nav;
    nav.r_I_m = Vec3(10, 0, 0);
    nav.q_BI = QuatFromAxisAngle(ax, 5.0 * kDegToRad);
    nav.mass_kg = p.mass.mass_wet_kg;
    nav.thrust_N = 604.0;
    gnc::PositionReference ref;
    ref.r_I_m = nav.r_I_m;
    const ControlOutput u = ctrl.Step(ref, nav, kLimits);
    CHECK(u.torque_des_B_Nm(axis) < 0.0);
    const double defl = axis == 1 ? u.vane_pitch_rad : u.vane_yaw_rad;
    CHECK(defl > 0.0);
    const Vec3 tau = ModelTorque(p, nav.thrust_N, u.vane_pitch_rad, u.vane_yaw_rad, u.vane_roll_rad);
    CHECK(tau(axis) < 0.0);
  }
}

TEST_CASE("allocation round trip: the model's torque equals the desired one when not saturated",
          "[control][allocation]") {
  const VehicleParams p = testsim::DtvParams();
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> ut(200.0, 850.0);
  std::uniform_real_distribution<double> uf(-1.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const double T = ut(rng);
    // Within authority: pitch/yaw up to ~70 % of l_T T sin(30 deg), roll small.
    const double tmax = 0.7 * 0.6 * T * 0.5;
    const Vec3 tau_des(0.15 * 0.05 * T * uf(rng), tmax * 0.7 * uf(rng), tmax * 0.7 * uf(rng));
    const AllocationOutput a = Allocate(p, T, tau_des, T, kLimits);
    REQUIRE_FALSE(a.vanes_limited);
    const Vec3 tau = ModelTorque(p, T, a.vane_pitch_rad, a.vane_yaw_rad, a.vane_roll_rad);
    CHECK((tau - tau_des).norm() <= 1e-9 * (1.0 + tau_des.norm()));
    // Axial force kept: T_cmd * d_x = desired thrust.
    const testsim::Sim sim(p, {});
    const double produced =
        sim.Produced(a.thrust_cmd_N, Vec3(a.vane_pitch_rad, a.vane_yaw_rad, 0.0));
    const double axial = testsim::Sim::JetForce_B(produced, a.vane_pitch_rad, a.vane_yaw_rad).x();
    if (!a.thrust_limited) CHECK(axial == Approx(T).epsilon(1e-12));
    ++checked;
  }
  CHECK(checked == 2000);
}

TEST_CASE("allocation saturation respects vane and thrust limits and keeps the torque direction",
          "[control][allocation]") {
  const VehicleParams p = testsim::DtvParams();
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> uf(-1.0, 1.0);
  for (const double vmax_deg : {30.0, 10.0}) {
    const gnc::EngineLimits lim{300.0, 700.0, vmax_deg * kDegToRad};
    for (int i = 0; i < 2000; ++i) {
      const double T_des = 1000.0 * std::abs(uf(rng));
      const Vec3 tau_des(100.0 * uf(rng), 800.0 * uf(rng), 800.0 * uf(rng));
      const AllocationOutput a = Allocate(p, T_des, tau_des, T_des, lim);
      const double vmax = lim.vane_max_rad + 1e-12;
      CHECK(std::abs(a.vane_pitch_rad) <= vmax);
      CHECK(std::abs(a.vane_yaw_rad) <= vmax);
      CHECK(std::abs(a.vane_roll_rad) + std::max(std::abs(a.vane_pitch_rad), std::abs(a.vane_yaw_rad)) <=
            vmax);
      CHECK(a.thrust_cmd_N >= lim.thrust_min_N);
      CHECK(a.thrust_cmd_N <= lim.thrust_max_N);
      const double t_eff = std::max(T_des, lim.thrust_min_N);
      const Vec3 tau = ModelTorque(p, t_eff, a.vane_pitch_rad, a.vane_yaw_rad, a.vane_roll_rad);
      // Pitch/yaw torque scaled along its own direction (priority over roll, never reversed).
      const Eigen::Vector2d want(tau_des.y(), tau_des.z());
      const Eigen::Vector2d got(tau.y(), tau.z());
      CHECK(std::abs(want.x() * got.y() - want.y() * got.x()) <= 1e-9 * want.squaredNorm());
      CHECK(want.dot(got) >= 0.0);
      CHECK(got.norm() <= want.norm() * (1.0 + 1e-12));
      if (a.vanes_limited) {
        const bool at_limit =
            std::abs(a.vane_pitch_rad) >= lim.vane_max_rad - 1e-9 ||
            std::abs(a.vane_yaw_rad) >= lim.vane_max_rad - 1e-9 ||
            std::abs(a.vane_roll_rad) + std::max(std::abs(a.vane_pitch_rad), std::abs(a.vane_yaw_rad)) >=
                lim.vane_max_rad - 1e-9;
        CHECK(at_limit);
      } else {
        CHECK((tau - tau_des).norm() <= 1e-9 * (1.0 + tau_des.norm()));
      }
    }
  }
  // A torque far beyond authority must flag saturation.
  const AllocationOutput a = Allocate(p, 600.0, Vec3(0, 1000.0, 0), 600.0, kLimits);
  CHECK(a.vanes_limited);
  CHECK(std::abs(a.vane_pitch_rad) == Approx(30.0 * kDegToRad).epsilon(1e-12));
}

TEST_CASE("vane loss follows eq. 18: quadratic in the deflections, capped at nu_D",
          "[control][allocation]") {
  const VehicleParams p = testsim::DtvParams();
  const double dmax = 30.0 * kDegToRad;
  CHECK(VaneLossFraction(p, 0.0, 0.0) == 0.0);
  CHECK(VaneLossFraction(p, dmax, 0.0) == Approx(0.05).epsilon(1e-12));
  CHECK(VaneLossFraction(p, 0.5 * dmax, 0.5 * dmax) == Approx(0.025).epsilon(1e-12));
  CHECK(VaneLossFraction(p, dmax, dmax) == Approx(0.05).epsilon(1e-12));
}

TEST_CASE("thrust-direction formula is a unit vector and matches the vane rotations",
          "[control][allocation]") {
  // d_B = R_z(dy)-then-R_y(dp) applied to x_B: rotating x_B about +y_B by dp gives -z_B for dp > 0.
  for (const double dp : {-0.4, 0.0, 0.3})
    for (const double dy : {-0.2, 0.0, 0.5}) {
      const Vec3 d = ThrustDirection_B(dp, dy);
      CHECK(d.norm() == Approx(1.0).epsilon(1e-14));
      const Mat3 Ry = DcmBodyToInertial(QuatFromAxisAngle(Vec3::UnitY(), dp));
      const Mat3 Rz = DcmBodyToInertial(QuatFromAxisAngle(Vec3::UnitZ(), dy));
      CHECK((Ry * Rz * Vec3::UnitX() - d).norm() < 1e-14);
    }
}
