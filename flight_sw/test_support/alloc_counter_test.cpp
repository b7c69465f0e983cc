// The allocation counter counts at the allocator: operator new, the C allocation functions and
// Eigen's aligned allocations (which bypass operator new), only on threads that count.
#include "flight_sw/test_support/alloc_counter.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include <Eigen/Core>

using fsvf::test::CountAllocationsOnThisThread;
using fsvf::test::CountedAllocations;

namespace {

// Keeps the compiler from eliding an allocation whose result is unused.
void Escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

// Allocations counted while `f` runs on this thread with counting on.
template <typename F>
std::uint64_t Counted(F&& f) {
  const std::uint64_t before = CountedAllocations();
  CountAllocationsOnThisThread(true);
  f();
  CountAllocationsOnThisThread(false);
  return CountedAllocations() - before;
}

}  // namespace

TEST_CASE("operator new and new[] are counted", "[alloc_counter]") {
  CHECK(Counted([] {
          auto p = std::make_unique<double>(1.0);
          Escape(p.get());
        }) == 1);
  CHECK(Counted([] {
          std::vector<int> v(100);
          Escape(v.data());
        }) == 1);
}

TEST_CASE("malloc, calloc and realloc are counted, free is not", "[alloc_counter]") {
  void* p = nullptr;
  CHECK(Counted([&] {
          p = std::malloc(64);
          Escape(p);
        }) == 1);
  CHECK(Counted([&] {
          p = std::realloc(p, 4096);
          Escape(p);
        }) == 1);
  CHECK(Counted([&] { std::free(p); }) == 0);
  CHECK(Counted([&] {
          p = std::calloc(8, 16);
          Escape(p);
        }) == 1);
  std::free(p);
}

TEST_CASE("aligned allocations are counted: aligned_alloc, posix_memalign", "[alloc_counter]") {
  void* p = nullptr;
  CHECK(Counted([&] {
          p = std::aligned_alloc(64, 256);
          Escape(p);
        }) == 1);
  std::free(p);
  p = nullptr;
  CHECK(Counted([&] {
          REQUIRE(posix_memalign(&p, 64, 256) == 0);
          Escape(p);
        }) == 1);
  std::free(p);
}

TEST_CASE("Eigen's aligned_malloc and aligned_allocator (they bypass operator new) are counted",
          "[alloc_counter][eigen]") {
  void* p = nullptr;
  CHECK(Counted([&] {
          p = Eigen::internal::aligned_malloc(256);
          Escape(p);
        }) == 1);
  Eigen::internal::aligned_free(p);
  CHECK(Counted([] {
          std::vector<Eigen::Vector4d, Eigen::aligned_allocator<Eigen::Vector4d>> v(8);
          Escape(v.data());
        }) == 1);
  CHECK(Counted([] {
          Eigen::MatrixXd m(20, 20);  // dynamic-size storage: Eigen's aligned_malloc
          Escape(m.data());
        }) == 1);
}

TEST_CASE("Only threads that turned counting on are counted", "[alloc_counter]") {
  std::atomic<bool> go{false};
  std::thread other([&go] {  // created before counting starts (std::thread allocates its state)
    while (!go.load()) std::this_thread::yield();
    void* p = std::malloc(32);
    Escape(p);
    std::free(p);
  });
  CHECK(Counted([&] {
          go.store(true);
          other.join();
        }) == 0);
}
