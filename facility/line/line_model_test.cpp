#include "facility/line/line_model.hpp"

#include <bitset>
#include <cmath>
#include <stdexcept>

#include <catch2/catch.hpp>

using fsvf::TimeNs;
using namespace fsvf::line;

namespace {
std::vector<std::uint8_t> Frame(std::size_t n, std::uint8_t seed = 0) {
  std::vector<std::uint8_t> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = static_cast<std::uint8_t>(seed + 37 * i);
  return f;
}
LineParams Baud(double baud) {
  LineParams p;
  p.baud = baud;
  return p;
}
}  // namespace

TEST_CASE("Line pacing: 10 bits per byte, frames queue behind each other", "[line]") {
  // 172-byte frames (docs/icd.md). 115200 baud: 172 * 10 / 115200 s = 14.930556 ms.
  LineDirection d(Baud(115200));
  d.Push(0, Frame(172));
  CHECK(d.NextArrival(false) == TimeNs{86806});       // 10 / 115200 s = 86805.6 ns
  CHECK(d.NextArrival(true) == TimeNs{14930556});
  CHECK(d.PopChunks(14930555).empty());
  const auto got = d.PopChunks(14930556);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == Frame(172));
  // The next frame, handed over at 10 ms, waits 4.930556 ms for the line: it ends at 29.861111 ms.
  d.Push(10'000'000, Frame(172, 1));
  CHECK(d.NextArrival(true) == TimeNs{29861111});
  CHECK(d.Stats().queue_delay_max_s == Approx(4.930556e-3).epsilon(1e-6));
  // 921600 baud with 0.5 ms latency: 172 * 10 / 921600 s = 1.866319 ms + 0.5 ms.
  LineParams p = Baud(921600);
  p.latency_s = 0.5e-3;
  LineDirection fast(p);
  fast.Push(1'000, Frame(172));
  CHECK(fast.NextArrival(true) == TimeNs{1'000 + 1'866'319 + 500'000});
  CHECK(fast.Stats().queue_delay_max_s == 0.0);
  // A byte stream receiver gets bytes as they arrive: after 1 ms, floor(1e6 / 10850.7) = 92 bytes.
  LineDirection stream(Baud(921600));
  stream.Push(0, Frame(172));
  CHECK(stream.PopBytes(1'000'000).size() == 92);
  CHECK(stream.PopBytes(2'000'000).size() == 80);
  CHECK(stream.Stats().bytes_out == 172);
}

TEST_CASE("Line datagrams: bytes count as delivered when the datagram is, not byte by byte", "[line]") {
  // A frame half across the line when the emulator stops is not delivered: it is in flight, whole.
  LineDirection d(Baud(921600));
  d.Push(0, Frame(172));
  CHECK(d.PopChunks(1'000'000).empty());  // 92 of its bytes have crossed
  CHECK(d.Stats().bytes_out == 0);
  CHECK(d.Stats().bytes_in - d.Stats().bytes_out == 172);
  REQUIRE(d.PopChunks(2'000'000).size() == 1);
  CHECK(d.Stats().bytes_out == 172);
}

TEST_CASE("Line queue: bytes beyond the transmit buffer are lost and counted", "[line]") {
  LineParams p = Baud(115200);
  p.queue_bytes = 100;
  LineDirection d(p);
  d.Push(0, Frame(172));  // byte i finds i bytes waiting: 100..171 overflow
  CHECK(d.Stats().bytes_overflow == 72);
  CHECK(d.Stats().queue_depth_max == 100);
  const auto got = d.PopChunks(1'000'000'000);
  REQUIRE(got.size() == 1);
  CHECK(got[0].size() == 100);
}

TEST_CASE("Line bit errors follow the binomial expectation (fixed seed)", "[line]") {
  LineParams p = Baud(1e9);
  p.ber = 1e-3;
  p.seed = 7;
  LineDirection d(p);
  std::int64_t differing_bits = 0, bits = 0;
  TimeNs t = 0;
  for (int k = 0; k < 5000; ++k, t += 1'000'000) {
    const auto sent = Frame(200, static_cast<std::uint8_t>(k));
    d.Push(t, sent);
    const auto got = d.PopChunks(t + 500'000);
    REQUIRE(got.size() == 1);
    REQUIRE(got[0].size() == sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) {
      differing_bits += static_cast<std::int64_t>(std::bitset<8>(sent[i] ^ got[0][i]).count());
    }
    bits += 8 * static_cast<std::int64_t>(sent.size());
  }
  // The received bytes against the sent ones (the reference), then the counter.
  const double n = static_cast<double>(bits), mean = n * p.ber, sd = std::sqrt(n * p.ber * (1 - p.ber));
  CHECK(std::abs(static_cast<double>(differing_bits) - mean) < 4 * sd);  // 8000 +- 358
  CHECK(d.Stats().bits_flipped == differing_bits);
  // ber = 0: the bytes arrive unchanged.
  LineDirection clean(Baud(1e9));
  clean.Push(0, Frame(1000));
  CHECK(clean.PopChunks(1'000'000'000)[0] == Frame(1000));
  CHECK(clean.Stats().bits_flipped == 0);
}

TEST_CASE("Line byte drops follow the binomial expectation and are repeatable", "[line]") {
  LineParams p = Baud(1e9);
  p.drop = 1e-2;
  p.seed = 11;
  const auto run = [&p]() {
    LineDirection d(p);
    std::vector<std::uint8_t> all;
    TimeNs t = 0;
    for (int k = 0; k < 1000; ++k, t += 1'000'000) {
      d.Push(t, Frame(100, static_cast<std::uint8_t>(k)));
      for (auto& c : d.PopChunks(t + 500'000)) all.insert(all.end(), c.begin(), c.end());
    }
    return std::make_pair(d.Stats(), all);
  };
  const auto [s, bytes] = run();
  const double n = 1e5, mean = n * p.drop, sd = std::sqrt(n * p.drop * (1 - p.drop));
  CHECK(std::abs(static_cast<double>(s.bytes_dropped) - mean) < 4 * sd);  // 1000 +- 126
  CHECK(s.bytes_in == 100'000);
  CHECK(s.bytes_out + s.bytes_dropped == s.bytes_in);
  CHECK(static_cast<std::int64_t>(bytes.size()) == s.bytes_out);
  CHECK(run().second == bytes);  // same seed, same line
}

TEST_CASE("Line latency and jitter: within [latency, latency + jitter), never reordered", "[line]") {
  LineParams p = Baud(1e9);  // 10 ns per byte
  p.latency_s = 0.5e-3;
  p.jitter_s = 0.2e-3;
  LineDirection d(p);
  TimeNs prev = 0;
  double lo = 1, hi = 0;
  for (int k = 0; k < 2000; ++k) {
    const TimeNs t = k * TimeNs{1'000'000};
    d.Push(t, Frame(10));
    const TimeNs arrival = *d.NextArrival(true);
    const double extra_s = static_cast<double>(arrival - t - 100) * 1e-9;
    lo = std::min(lo, extra_s);
    hi = std::max(hi, extra_s);
    CHECK(arrival >= prev);
    prev = arrival;
    (void)d.PopChunks(arrival);
  }
  CHECK(lo >= 0.5e-3 - 1e-9);
  CHECK(hi < 0.7e-3 + 1e-9);
  CHECK(hi - lo > 0.19e-3);  // the draws cover the interval
}

TEST_CASE("Line parameters: every key, and errors naming the key", "[line]") {
  const LineParams p = ParseLineParams("baud=921600,ber=1e-6,latency_ms=0.5,jitter_ms=0.2,drop=1e-7,queue_bytes=512,seed=3");
  CHECK(p.baud == 921600);
  CHECK(p.ber == 1e-6);
  CHECK(p.latency_s == Approx(0.5e-3));
  CHECK(p.jitter_s == Approx(0.2e-3));
  CHECK(p.drop == 1e-7);
  CHECK(p.queue_bytes == 512);
  CHECK(p.seed == 3);
  const auto error_of = [](const std::string& text) {
    try {
      (void)ParseLineParams(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error_of("baud=nan") == "baud: 'nan' is not a finite number");
  CHECK(error_of("baud=0").rfind("baud: '0' must be in (0", 0) == 0);
  CHECK(error_of("ber=-1").rfind("ber: '-1' must be in [0, 1)", 0) == 0);
  CHECK(error_of("latency_ms=inf") == "latency_ms: 'inf' is not a finite number");
  CHECK(error_of("baudrate=9600").rfind("unknown key 'baudrate'", 0) == 0);
  CHECK(error_of("baud").rfind("'baud': expected key=value", 0) == 0);
}
