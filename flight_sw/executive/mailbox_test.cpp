#include "flight_sw/executive/mailbox.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

using fsvf::exec::Mailbox;

namespace {

// A value whose assignment can be held up on one chosen thread: lets a test freeze the writer (or the
// reader) in the middle of its copy and prove that the other side still goes on.
thread_local bool t_gate_here = false;
std::atomic<bool> g_gate_closed{false};
std::atomic<bool> g_inside{false};

struct Gated {
  int value = 0;
  Gated() = default;
  explicit Gated(int v) : value(v) {}
  Gated(const Gated& o) = default;
  Gated& operator=(const Gated& o) {
    value = o.value;
    Hold();
    return *this;
  }
  Gated& operator=(Gated&& o) noexcept {
    value = o.value;
    Hold();
    return *this;
  }
  static void Hold() {
    if (!t_gate_here) return;
    g_inside = true;
    while (g_gate_closed.load()) std::this_thread::yield();
    g_inside = false;
  }
};

void WaitInside() {
  while (!g_inside.load()) std::this_thread::yield();
}

}  // namespace

TEST_CASE("Mailbox: the latest value wins and older unread values are counted as overwritten",
          "[executive][mailbox]") {
  Mailbox<int> box;
  int out = -1;
  fsvf::TimeNs t = 0;
  CHECK_FALSE(box.Read(out));
  box.Write(1, 100);
  box.Write(2, 200);
  box.Write(3, 300);
  CHECK(box.HasNew());
  REQUIRE(box.Read(out, &t));
  CHECK(out == 3);
  CHECK(t == 300);
  CHECK(box.LastReadSeq() == 3);
  CHECK(box.Overwritten() == 2);
  CHECK_FALSE(box.Read(out));  // read once only
  box.Write(4, 400);
  REQUIRE(box.Read(out, &t));
  CHECK(out == 4);
  CHECK(t == 400);
}

TEST_CASE("Mailbox: the reader never waits for a writer stuck in the middle of a write",
          "[executive][mailbox]") {
  Mailbox<Gated> box;
  box.Write(Gated(1), 1);
  g_gate_closed = true;
  std::thread writer([&] {
    t_gate_here = true;
    box.Write(Gated(2), 2);
    t_gate_here = false;
  });
  WaitInside();  // the writer is frozen inside its copy
  Gated out;
  CHECK(box.Read(out));  // returns at once with the last complete value
  CHECK(out.value == 1);
  CHECK_FALSE(box.Read(out));
  g_gate_closed = false;
  writer.join();
  REQUIRE(box.Read(out));
  CHECK(out.value == 2);
}

TEST_CASE("Mailbox: the writer never waits for a reader stuck in the middle of a read",
          "[executive][mailbox]") {
  Mailbox<Gated> box;
  box.Write(Gated(1), 1);
  g_gate_closed = true;
  Gated held;
  std::thread reader([&] {
    t_gate_here = true;
    (void)box.Read(held);
    t_gate_here = false;
  });
  WaitInside();  // the reader is frozen inside its copy
  for (int i = 2; i <= 6; ++i) box.Write(Gated(i), i);  // all complete while the reader is stuck
  g_gate_closed = false;
  reader.join();
  CHECK(held.value == 1);
  Gated out;
  REQUIRE(box.Read(out));
  CHECK(out.value == 6);
  CHECK(box.Overwritten() == 4);
}

TEST_CASE("Mailbox: concurrent writer and reader see whole values in increasing order",
          "[executive][mailbox]") {
  struct Pair {
    long a = 0;
    long b = 0;  // always -3 a: a torn value would break it
  };
  Mailbox<Pair> box;
  constexpr long kN = 200000;
  std::thread writer([&] {
    for (long i = 1; i <= kN; ++i) box.Write(Pair{i, -3 * i}, i);
  });
  long last = 0;
  long reads = 0;
  bool torn = false;
  bool order = true;
  Pair p;
  fsvf::TimeNs t = 0;
  while (last < kN) {
    if (box.Read(p, &t)) {
      ++reads;
      if (p.b != -3 * p.a || t != p.a) torn = true;
      if (p.a <= last) order = false;
      last = p.a;
    }
  }
  writer.join();
  CHECK_FALSE(torn);
  CHECK(order);
  CHECK(last == kN);
  CHECK(reads >= 1);
  CHECK(static_cast<long>(box.Overwritten()) == kN - reads);
}
