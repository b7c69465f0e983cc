// The braking certificate against independent references: closed forms of constant thrust and of a
// first-order engine lag (no drag, constant mass), step halving, the "can brake" cases, and the
// simulator's capture of the fault state.
#include <cmath>
#include <functional>

#include <catch2/catch.hpp>

#include "vehicle_sim/braking_bound.hpp"
#include "vehicle_sim/sim_run_outputs.hpp"
#include "vehicle_sim/test_support/sim_fixture.hpp"

using namespace fsvf;
using namespace fsvf::vsim;

namespace {

constexpr double kG0 = 9.80665;
constexpr double kM_kg = 100.0;

// No drag, no altitude loss, no fuel flow: the vertical motion has closed forms.
ModelParams Plain(double tau_s) {
  ModelParams p;
  p.mass_dry_kg = 50.0;
  p.inertia_kgm2 = Vec3(2, 10, 10);
  p.gravity_mps2 = kG0;
  p.lever_thrust_m = 0.6;
  p.lever_pressure_m = 0.1;
  p.nu_D = 0.1;
  p.vane_design_max_rad = 0.3;
  p.engine_tau_s = tau_s;
  p.vane_tau_s = 0.05;
  p.vane_rate_radps = 5.0;
  return p;
}

// The flight software's last input before the bound takes over: a low command, vanes deflected.
ModelInput Input(double thrust_max_N) {
  ModelInput in;
  in.thrust_target = ThrustTarget::kCommand;
  in.thrust_cmd_gross_N = 0.3 * kM_kg * kG0;
  in.thrust_min_N = 0.1 * kM_kg * kG0;
  in.thrust_max_N = thrust_max_N;
  in.thrust_rate_max_Nps = 1e12;  // no spool-rate limit: the pure lag
  in.vane_cmd_rad[0] = 0.2;
  in.vane_cmd_rad[1] = -0.1;
  in.vane_max_rad = 0.3;
  return in;
}

// A tilted, rotating vehicle with its vanes deflected: the bound must make it upright and vane-free.
StateVector State(double h_m, double v_up_mps, double thrust_gross_N) {
  StateVector x{};
  x[kMass] = kM_kg;
  x[kPos] = h_m;
  x[kVel] = v_up_mps;
  const double half = 0.5 * 20.0 * kDegToRad;  // 20 deg about y_B
  x[kQuat] = std::cos(half);
  x[kQuat + 2] = std::sin(half);
  x[kRate + 1] = 0.3;
  x[kThrustGross] = thrust_gross_N;
  x[kVanePitch] = 0.2;
  x[kVaneYaw] = -0.1;
  return x;
}

double Bisect(const std::function<double(double)>& g, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((g(lo) < 0) == (g(mid) < 0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("constant thrust: v^2 = v0^2 - 2 a d exactly (contact and soft)", "[braking_bound]") {
  const double T = 1.5 * kM_kg * kG0;      // already at full thrust: no lag to follow
  const double a = T / kM_kg - kG0;        // 0.5 g upward
  const ModelParams p = Plain(0.05);
  // From 5 m at 10 m/s: stopping to 0.6 m/s needs (100 - 0.36) / (2a) = 10.16 m > 5 m -> contact.
  const BrakingBound hit = ComputeBrakingBound(3.0, State(5.0, -10.0, T), Input(T), p);
  REQUIRE(hit.min_touchdown_speed_mps);
  CHECK_FALSE(hit.soft_at_height_m);
  CHECK(*hit.min_touchdown_speed_mps == Approx(std::sqrt(100.0 - 2.0 * a * 5.0)).epsilon(1e-12));
  CHECK(hit.t_fault_s == 3.0);
  CHECK(hit.thrust_max_N == Approx(T).epsilon(1e-15));
  CHECK(hit.weight_N == Approx(kM_kg * kG0).epsilon(1e-15));
  // Produced thrust at the fault: the vane loss nu_D (0.2^2 + 0.1^2) / 0.3^2 of the deflected state.
  CHECK(hit.thrust_N == Approx(T * (1.0 - 0.1 * 0.05 / 0.09)).epsilon(1e-12));
  // From 20 m: soft (0.6 m/s) at 20 - 10.16 m.
  const BrakingBound soft = ComputeBrakingBound(3.0, State(20.0, -10.0, T), Input(T), p);
  CHECK_FALSE(soft.min_touchdown_speed_mps);
  REQUIRE(soft.soft_at_height_m);
  CHECK(*soft.soft_at_height_m == Approx(20.0 - (100.0 - 0.36) / (2.0 * a)).epsilon(1e-12));
}

TEST_CASE("first-order engine lag: the closed form of T(t) = Tmax - (Tmax - T0) e^(-t/tau)",
          "[braking_bound]") {
  const double tau = 0.3, m = kM_kg;
  const double T0 = 0.6 * m * kG0, Tmax = 1.5 * m * kG0;
  const double A = Tmax / m - kG0, B = (Tmax - T0) / m;
  const ModelParams p = Plain(tau);
  // v(t) = v0 + A t - B tau (1 - e^(-t/tau));  h(t) = h0 + v0 t + A t^2/2 - B tau (t - tau (1 - e^(-t/tau)))
  auto v = [&](double v0, double t) { return v0 + A * t - B * tau * (1.0 - std::exp(-t / tau)); };
  auto h = [&](double h0, double v0, double t) {
    return h0 + v0 * t + 0.5 * A * t * t - B * tau * (t - tau * (1.0 - std::exp(-t / tau)));
  };
  // Contact: from 8 m at 12 m/s (v keeps falling until the thrust passes the weight).
  const double tc = Bisect([&](double t) { return h(8.0, -12.0, t); }, 0.0, 2.0);
  REQUIRE(v(-12.0, tc) < -0.6);
  const BrakingBound hit = ComputeBrakingBound(0.0, State(8.0, -12.0, T0), Input(Tmax), p);
  REQUIRE(hit.min_touchdown_speed_mps);
  CHECK(*hit.min_touchdown_speed_mps == Approx(-v(-12.0, tc)).margin(1e-6));
  CHECK(hit.t_end_s == Approx(tc).margin(1e-6));
  // Soft: from 40 m, the upward crossing of -0.6 m/s after the speed's minimum (thrust = weight).
  const double t_min = -tau * std::log((Tmax - m * kG0) / (Tmax - T0));
  const double ts = Bisect([&](double t) { return v(-12.0, t) + 0.6; }, t_min, 20.0);
  const BrakingBound soft = ComputeBrakingBound(0.0, State(40.0, -12.0, T0), Input(Tmax), p);
  REQUIRE(soft.soft_at_height_m);
  CHECK(*soft.soft_at_height_m == Approx(h(40.0, -12.0, ts)).margin(1e-6));
  CHECK(soft.t_end_s == Approx(ts).margin(1e-6));
}

TEST_CASE("the bound does not depend on the step (1 ms vs 0.25 ms, drag, altitude loss, fuel flow)",
          "[braking_bound]") {
  ModelParams p = Plain(0.35);
  p.cd_area_axial_m2 = 0.08;
  p.cd_area_lateral_m2 = 0.45;
  p.ram_drag_s_per_m = 1.0 / 450.0;
  p.alpha_s_per_m = 4e-4;
  p.beta_per_m = 1e-4;
  ModelInput in = Input(1.2 * kM_kg * kG0);
  in.thrust_rate_max_Nps = 600.0;
  in.wind_I_mps = Vec3(0, 4, -3);
  const StateVector x = State(6.0, -8.0, 0.7 * kM_kg * kG0);
  BrakingBoundParams fine;
  fine.step_s = 0.25e-3;
  const BrakingBound a = ComputeBrakingBound(0.0, x, in, p);
  const BrakingBound b = ComputeBrakingBound(0.0, x, in, p, fine);
  REQUIRE(a.min_touchdown_speed_mps);
  REQUIRE(b.min_touchdown_speed_mps);
  CHECK(*a.min_touchdown_speed_mps == Approx(*b.min_touchdown_speed_mps).margin(1e-9));
  CHECK(a.steps > 0);
}

TEST_CASE("a climb or a slow descent with the thrust to stop can brake; without it, it falls",
          "[braking_bound]") {
  const double T = 1.2 * kM_kg * kG0;
  const ModelParams p = Plain(0.3);
  const BrakingBound climb = ComputeBrakingBound(0.0, State(30.0, 3.0, T), Input(T), p);
  CHECK_FALSE(climb.min_touchdown_speed_mps);
  REQUIRE(climb.soft_at_height_m);
  CHECK(*climb.soft_at_height_m == 30.0);
  CHECK(climb.t_end_s == 0.0);
  const BrakingBound slow = ComputeBrakingBound(0.0, State(3.0, -0.3, T), Input(T), p);
  REQUIRE(slow.soft_at_height_m);
  CHECK(*slow.soft_at_height_m == 3.0);
  // Thrust below the weight (0.8 mg, held): a climb at 3 m/s from 10 m reaches the ground at
  // sqrt(3^2 + 2 (0.2 g) 10) (energy, constant deceleration 0.2 g downward).
  const double Tw = 0.8 * kM_kg * kG0;
  const BrakingBound fall = ComputeBrakingBound(0.0, State(10.0, 3.0, Tw), Input(Tw), p);
  REQUIRE(fall.min_touchdown_speed_mps);
  CHECK(*fall.min_touchdown_speed_mps == Approx(std::sqrt(9.0 + 2.0 * 0.2 * kG0 * 10.0)).epsilon(1e-12));
}

TEST_CASE("the simulator captures the first propulsion fault in flight, not a vane fault",
          "[braking_bound][vehicle_sim]") {
  using namespace fsvf::vsim::test;
  SimMissionParams m = Airborne(600.0);
  m.initial.r_I_m = Vec3(20, 0, 0);
  m.initial.v_I_mps = Vec3(-6, 0, 0);
  FaultParams vane;
  vane.type = FaultType::kVaneRange;
  vane.t_s = 0.2;
  vane.vane_max_rad = 0.1;
  FaultParams range;
  range.type = FaultType::kThrustRange;
  range.t_s = 0.505;
  range.thrust_min_N = 200.0;
  range.thrust_max_N = 650.0;
  m.faults = {vane, range};
  VehicleSimulator sim(TestVehicle(), m);
  RunTo(sim, 500 * kNsPerMs, Cmd(600.0));
  CHECK_FALSE(sim.PropulsionFault());
  CHECK_FALSE(BrakingBoundFacts(sim));
  const StateVector before = sim.State();
  RunTo(sim, 600 * kNsPerMs, Cmd(600.0));
  const auto& pf = sim.PropulsionFault();
  REQUIRE(pf);
  CHECK(pf->t_s == 0.505);
  CHECK(pf->type == FaultType::kThrustRange);
  CHECK(pf->input.thrust_max_N == 650.0);
  CHECK(pf->x[kPos] < before[kPos]);
  // The bound of the captured state is what the run record carries.
  const auto facts = BrakingBoundFacts(sim);
  REQUIRE(facts);
  const BrakingBound direct = ComputeBrakingBound(pf->t_s, pf->x, pf->input, sim.Model());
  CHECK(facts->fault_kind == "thrust_range");
  CHECK(facts->height_m == direct.height_m);
  CHECK(facts->min_touchdown_speed_mps == direct.min_touchdown_speed_mps);
  CHECK(facts->soft_at_height_m == direct.soft_at_height_m);
  // 650 N on 61.6 kg (a = 0.75 m/s^2 at most) from ~17 m at ~6 m/s: no soft landing is left.
  CHECK(facts->min_touchdown_speed_mps);
}
