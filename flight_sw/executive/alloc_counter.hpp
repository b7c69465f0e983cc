#pragma once
// Test helper: the test executable replaces the global operator new/delete (alloc_counter.cpp) and
// counts allocations made by threads that set CountAllocationsOnThisThread(true).
#include <cstdint>

namespace fsvf::exec::test {

void CountAllocationsOnThisThread(bool on);
/// Allocations counted so far (all counting threads).
std::uint64_t CountedAllocations();

}  // namespace fsvf::exec::test
