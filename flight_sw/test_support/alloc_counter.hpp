#pragma once
// Test fixture: counts heap allocations at the allocator, made by threads that turned counting on.
// Linked into a test executable, alloc_counter.cpp replaces malloc, calloc, realloc, posix_memalign,
// aligned_alloc, memalign, valloc, pvalloc and the global operator new (which calls malloc), so allocations that bypass
// operator new (Eigen's aligned_malloc, C code) are counted too. Under ASan/TSan, which own malloc, it
// counts through the sanitizer's allocation hook instead (same coverage).
#include <cstdint>

namespace fsvf::test {

void CountAllocationsOnThisThread(bool on);
/// Allocations counted so far (all counting threads).
[[nodiscard]] std::uint64_t CountedAllocations();

}  // namespace fsvf::test
