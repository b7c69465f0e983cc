// The project's floating-point contract across ISAs: every project target compiles with
// -ffp-contract=off (cmake/options.cmake, FSVF_FP_FLAGS), so a*b+c rounds twice (multiply, then add)
// on arm64 too, where GCC would otherwise fuse it into one FMA (rounded once). Runs on the host and,
// in the arm64 build, under qemu-aarch64: there it fails if the flag is lost (measured: built without
// it, the arm64 result is 3.23 exactly, 0x1.9d70a3d70a3d7p+1).
#include <cmath>
#include <cstdint>
#include <cstring>

#include <catch2/catch.hpp>

namespace {

std::uint64_t Bits(double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

// Not constant-folded: the operands come through volatile loads.
double MulAdd(double a, double b, double c) { return a * b + c; }

}  // namespace

TEST_CASE("a*b+c is not contracted into an FMA (-ffp-contract=off on every ISA we build for)",
          "[target][fp]") {
  volatile double a = 1.1;
  volatile double b = 2.3;
  volatile double c = 0.7;
  const double got = MulAdd(a, b, c);
  // Independent references: the separately rounded product plus c, and the fused result std::fma
  // (always one rounding, in software where the ISA has no FMA).
  volatile double product = a * b;
  const double two_roundings = product + c;
  const double fused = std::fma(a, b, c);
  REQUIRE(Bits(two_roundings) != Bits(fused));  // the operands tell the two apart
  CHECK(Bits(got) == Bits(two_roundings));
  CHECK(Bits(got) == Bits(3.2299999999999995));
  CHECK(Bits(fused) == Bits(3.23));
}
