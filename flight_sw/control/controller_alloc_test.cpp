// Step must not allocate (fixed-size Eigen only): count global operator new calls around it.
#include <atomic>
#include <cstdlib>

#include <catch2/catch.hpp>

#include "common/math/rotation.hpp"
#include "flight_sw/test_support/dtv_sim_fixture.hpp"
#include "flight_sw/control/controller.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Interposes glibc's malloc family in this test executable: counts operator new (libstdc++ calls
// malloc) and Eigen's own aligned_malloc (which calls std::malloc directly) alike.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)  // they own malloc
#define FSVF_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t s);
void* __libc_realloc(void* p, std::size_t n);
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}
#endif

using namespace fsvf;
using namespace fsvf::control;

TEST_CASE("Controller::Step performs no heap allocation", "[control][realtime]") {
#ifndef FSVF_COUNT_MALLOC
  WARN("malloc counting disabled under ASan/TSan");
  return;
#endif
  const VehicleParams p = testsim::DtvParams();
  const Controller ctrl(p, ControlParams{});
  gnc::NavState nav;
  nav.r_I_m = Vec3(10, 1, -2);
  nav.v_I_mps = Vec3(0.5, 3.0, -1.0);
  nav.q_BI = QuatFromAxisAngle(Vec3(0.2, 1.0, 0.5), 0.2);
  nav.w_B_radps = Vec3(0.1, -0.2, 0.3);
  nav.mass_kg = 60.0;
  nav.thrust_N = 610.0;
  gnc::PositionReference ref;
  ref.r_I_m = Vec3(12, 5, 0);
  ref.a_I_mps2 = Vec3(0.1, 0.2, 0.0);
  const gnc::EngineLimits lim{130.0, 900.0, 0.5};
  const long before = g_allocations.load();
  double sink = 0.0;
  for (int i = 0; i < 1000; ++i) {
    nav.r_I_m.y() += 0.01;
    const ControlOutput u = ctrl.Step(ref, nav, lim, Vec3(0.0, 3.0, 1.0));
    sink += u.thrust_cmd_N;
  }
  const long after = g_allocations.load();
  CHECK(sink > 0.0);
  CHECK(after - before == 0);
  // The stateful Step (disturbance observer updated each period) allocates nothing either.
  Controller live(p, ControlParams{});
  live.ResetDisturbanceEstimate(/*airborne=*/true);
  const long before_live = g_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    nav.t_ns += 10'000'000;
    nav.r_I_m.y() += 0.01;
    const ControlOutput u = live.Step(ref, nav, lim, Vec3(0.0, 3.0, 1.0));
    sink += u.thrust_cmd_N + u.disturbance_est_I_mps2.norm();
  }
  CHECK(g_allocations.load() - before_live == 0);
  CHECK(live.DisturbanceEstimate().airborne);
  // The counter sees Eigen's dynamic matrices (the Riccati solver's).
  const long b2 = g_allocations.load();
  {
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(4, 4);
    sink += m.sum();
  }
  CHECK(g_allocations.load() > b2);
}
