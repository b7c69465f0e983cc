#include "flight_sw/executive/ring_buffer.hpp"

#include <catch2/catch.hpp>

#include <thread>

#include "flight_sw/executive/histogram.hpp"

using fsvf::exec::SpscRing;

TEST_CASE("Ring: a full ring drops records and the sequence numbers show the gap",
          "[executive][ring]") {
  SpscRing<int> ring(8);
  REQUIRE(ring.Capacity() == 8);
  int accepted = 0;
  for (int i = 0; i < 20; ++i) accepted += ring.Push(i) ? 1 : 0;
  CHECK(accepted == 8);
  CHECK(ring.Dropped() == 12);
  SpscRing<int>::Record r;
  for (std::uint64_t i = 0; i < 8; ++i) {
    REQUIRE(ring.Pop(r));
    CHECK(r.seq == i);
    CHECK(r.value == static_cast<int>(i));
  }
  CHECK_FALSE(ring.Pop(r));
  REQUIRE(ring.Push(99));
  REQUIRE(ring.Pop(r));
  CHECK(r.seq == 20);  // 8..19 were dropped: the gap is visible
  CHECK(r.value == 99);
}

TEST_CASE("Ring: concurrent producer and consumer lose nothing that was accepted",
          "[executive][ring]") {
  SpscRing<std::uint64_t> ring(64);
  constexpr std::uint64_t kN = 200000;
  std::uint64_t accepted = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN; ++i) accepted += ring.Push(i * 7) ? 1 : 0;
  });
  std::uint64_t popped = 0;
  std::uint64_t last_seq = 0;
  bool ok = true;
  SpscRing<std::uint64_t>::Record r;
  auto drain = [&] {
    while (ring.Pop(r)) {
      if (r.value != r.seq * 7 || (popped > 0 && r.seq <= last_seq)) ok = false;
      last_seq = r.seq;
      ++popped;
    }
  };
  while (popped + ring.Dropped() < kN) drain();
  producer.join();
  drain();
  CHECK(ok);
  CHECK(popped == accepted);
  CHECK(popped + ring.Dropped() == kN);
}

TEST_CASE("Histogram: quantiles of a uniform sample are within one bin", "[executive][histogram]") {
  fsvf::exec::Histogram h(1000, 100);  // 1 us bins up to 100 us
  for (int i = 0; i < 1000; ++i) h.Add(i * 100);  // 0 .. 99.9 us, uniform
  CHECK(h.Count() == 1000);
  CHECK(h.Max() == 99900);
  CHECK(std::abs(h.Quantile(0.5) - 50000) <= 1000);
  CHECK(std::abs(h.Quantile(0.99) - 99000) <= 1000);
  h.Add(5'000'000);  // beyond the last bin: overflow, reported as the max
  CHECK(h.Overflow() == 1);
  CHECK(h.Quantile(1.0) == 5'000'000);
}
