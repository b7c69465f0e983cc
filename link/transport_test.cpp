// Transports and the endpoint on loopback UDP and pseudo-terminals: round trips, rates, peer loss,
// non-blocking writes, handshake over a real socket, link-spec parsing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "common/config/config_node.hpp"
#include "common/time/monotonic_clock.hpp"
#include "link/link_endpoint.hpp"
#include "link/link_spec.hpp"
#include "link/test_messages.hpp"

using namespace fsvf;
using namespace fsvf::link;

namespace {


struct UdpPair {
  std::unique_ptr<UdpTransport> a;
  std::unique_ptr<UdpTransport> b;
};
UdpPair MakeUdpPair() {
  UdpPair p;
  p.a = std::make_unique<UdpTransport>(UdpConfig{});
  p.b = std::make_unique<UdpTransport>(UdpConfig{});
  p.a->SetRemotePort(p.b->LocalPort());
  p.b->SetRemotePort(p.a->LocalPort());
  return p;
}

// Handshake parameters of one role, quick enough for a test (20 ms resend, 2 s timeout).
HandshakeParams QuickHandshake(Role role) {
  return {.role = role, .resend_interval_ns = 20 * kNsPerMs, .timeout_ns = 2 * kNsPerSecond};
}

// Both sides' handshakes at once (the simulator's on a thread): {simulator's, flight software's}.
std::pair<HandshakeOutcome, HandshakeOutcome> HandshakeBoth(LinkEndpoint& sim, LinkEndpoint& fsw) {
  HandshakeOutcome a;
  std::thread t([&] { a = sim.Handshake(QuickHandshake(Role::kVehicleSim)); });
  const HandshakeOutcome b = fsw.Handshake(QuickHandshake(Role::kFlightSw));
  t.join();
  return {a, b};
}

// Waits for the next message (skipping nothing): fails the test on anything but a message.
AnyMessage Expect(LinkEndpoint& ep, TimeNs timeout_ns = 500 * kNsPerMs) {
  const PollResult r = ep.Poll(timeout_ns);
  INFO("poll status " << PollStatusName(r.status));
  REQUIRE(r.status == PollStatus::kMessage);
  return r.message;
}

// 1000 lockstep round trips sim -> fsw -> sim, every message checked bit-exactly.
void PingPong(LinkEndpoint& sim, LinkEndpoint& fsw, const char* what) {
  std::mt19937_64 rng(5);
  std::vector<TimeNs> rtt;
  const TimeNs t0 = MonotonicNowNs();
  for (int k = 0; k < 1000; ++k) {
    const msg::SensorFrame s = testing::RandomSensorFrame(rng);
    const msg::ActuatorCommand c = testing::RandomActuatorCommand(rng);
    const TimeNs ts = MonotonicNowNs();
    REQUIRE(sim.Send(s) == WriteStatus::kSent);
    const AnyMessage got_s = Expect(fsw);
    REQUIRE(testing::BitEqual(got_s, AnyMessage{s}));
    REQUIRE(fsw.Send(c) == WriteStatus::kSent);
    const AnyMessage got_c = Expect(sim);
    REQUIRE(testing::BitEqual(got_c, AnyMessage{c}));
    rtt.push_back(MonotonicNowNs() - ts);
  }
  const double secs = NsToSeconds(MonotonicNowNs() - t0);
  std::sort(rtt.begin(), rtt.end());
  std::printf("[link] %s: 1000 round trips (2000 frames) in %.3f s = %.0f round trips/s, rtt p50 %.1f us, "
              "p99 %.1f us, max %.1f us\n",
              what, secs, 1000.0 / secs, static_cast<double>(rtt[500]) / 1e3,
              static_cast<double>(rtt[990]) / 1e3, static_cast<double>(rtt.back()) / 1e3);
  const LinkStats a = sim.Stats();
  const LinkStats b = fsw.Stats();
  CHECK(a.frames_out == 1000);
  CHECK(b.frames_in == 1000);
  CHECK(a.frames_in == 1000);
  CHECK(a.crc_errors + b.crc_errors + a.frames_lost + b.frames_lost + a.bytes_discarded + b.bytes_discarded == 0);
  CHECK(a.frames_dropped_out + b.frames_dropped_out == 0);
  CHECK(secs < 10.0);  // a 100 Hz G&C needs 100 round trips/s; loopback does far more
}

}  // namespace

TEST_CASE("UDP loopback: 1000 lockstep round trips arrive bit-exact, in order, none lost",
          "[link][transport][udp]") {
  UdpPair p = MakeUdpPair();
  LinkEndpoint sim(std::move(p.a), {.role = Role::kVehicleSim});
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
  PingPong(sim, fsw, "udp");
}

TEST_CASE("pty pair: 1000 lockstep round trips arrive bit-exact over a raw pseudo-terminal",
          "[link][transport][pty]") {
  PtyMaster m = CreatePtyPair();
  REQUIRE(m.slave_path.starts_with("/dev/pts/"));
  LinkEndpoint sim(std::move(m.transport), {.role = Role::kVehicleSim});
  LinkEndpoint fsw(OpenSerial(m.slave_path, 921600), {.role = Role::kFlightSw});
  PingPong(sim, fsw, "pty");
}

TEST_CASE("UDP: a silent peer is declared lost after the valid-frame timeout", "[link][transport][udp]") {
  UdpPair p = MakeUdpPair();
  const std::uint16_t fsw_port = p.b->LocalPort();
  const TimeNs timeout = 200 * kNsPerMs;
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw, .peer_timeout_ns = timeout});
  TimeNs t_last = 0;
  std::uint16_t sim_port = 0;
  {
    sim_port = p.a->LocalPort();
    LinkEndpoint sim(std::move(p.a), {.role = Role::kVehicleSim});
    for (int k = 0; k < 10; ++k) {
      sim.Send(msg::SensorFrame{});
      Expect(fsw);
    }
    t_last = MonotonicNowNs();
    CHECK(fsw.Peer() == PeerState::kAlive);
  }  // the simulator is gone: UDP says nothing at all
  const PollResult r = fsw.Poll(2 * kNsPerSecond);  // one long Poll: the loss must still be on time
  const TimeNs detected = MonotonicNowNs() - t_last;
  std::printf("[link] udp silence detected after %.1f ms (timeout %.0f ms)\n",
              static_cast<double>(detected) / 1e6, static_cast<double>(timeout) / 1e6);
  CHECK(r.status == PollStatus::kPeerLost);
  CHECK(detected >= timeout);
  CHECK(detected < timeout + 100 * kNsPerMs);
  CHECK(fsw.Stats().peer_loss_events == 1);
  CHECK(fsw.Poll(10 * kNsPerMs).status == PollStatus::kPeerLost);  // stays lost while silent
  // The simulator comes back on the same port: the link recovers (the executables decide policy).
  UdpConfig c;
  c.local_port = sim_port;
  c.remote_port = fsw_port;
  LinkEndpoint sim2(std::make_unique<UdpTransport>(c), {.role = Role::kVehicleSim});
  sim2.Send(msg::SensorFrame{});
  CHECK(fsw.Poll(500 * kNsPerMs).status == PollStatus::kMessage);
  CHECK(fsw.Peer() == PeerState::kAlive);
}

TEST_CASE("UDP: garbage from the peer's address does not keep a dead link alive",
          "[link][transport][udp]") {
  UdpPair p = MakeUdpPair();
  UdpTransport& raw = *p.a;
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw, .peer_timeout_ns = 100 * kNsPerMs});
  std::uint8_t frame[kMaxFrameSize];
  const std::size_t n = EncodeMessage(msg::SensorFrame{}, 0, frame);
  raw.Write({frame, n});
  Expect(fsw);
  const TimeNs t0 = MonotonicNowNs();
  frame[30] ^= 1;  // corrupt: CRC fails
  PollResult r;
  do {
    raw.Write({frame, n});
    r = fsw.Poll(10 * kNsPerMs);
  } while (r.status == PollStatus::kTimeout && MonotonicNowNs() - t0 < kNsPerSecond);
  CHECK(r.status == PollStatus::kPeerLost);
  CHECK(fsw.Stats().crc_errors > 5);
}

TEST_CASE("pty: the other end closing is reported at once (EIO / EOF), both directions",
          "[link][transport][pty]") {
  SECTION("slave closes, master sees EIO") {
    PtyMaster m = CreatePtyPair();
    LinkEndpoint sim(std::move(m.transport), {.role = Role::kVehicleSim});
    {
      LinkEndpoint fsw(OpenSerial(m.slave_path, 115200), {.role = Role::kFlightSw});
      fsw.Send(msg::ActuatorCommand{});
      Expect(sim);
    }
    const TimeNs t0 = MonotonicNowNs();
    const PollResult r = sim.Poll(kNsPerSecond);
    CHECK(r.status == PollStatus::kPeerClosed);
    CHECK(MonotonicNowNs() - t0 < 50 * kNsPerMs);
  }
  SECTION("master closes, slave sees EOF") {
    PtyMaster m = CreatePtyPair();
    LinkEndpoint fsw(OpenSerial(m.slave_path, 115200), {.role = Role::kFlightSw});
    {
      LinkEndpoint sim(std::move(m.transport), {.role = Role::kVehicleSim});
      sim.Send(msg::SensorFrame{});
      Expect(fsw);
    }
    const TimeNs t0 = MonotonicNowNs();
    const PollResult r = fsw.Poll(kNsPerSecond);
    CHECK(r.status == PollStatus::kPeerClosed);
    CHECK(MonotonicNowNs() - t0 < 50 * kNsPerMs);
  }
}

TEST_CASE("pty: writes never block when the reader stalls; whole frames are dropped and counted",
          "[link][transport][pty]") {
  PtyMaster m = CreatePtyPair(4096);
  auto reader = OpenSerial(m.slave_path, 921600);  // opened, never read
  Transport& w = *m.transport;
  std::uint8_t frame[kMaxFrameSize];
  const std::size_t n = EncodeMessage(msg::SensorFrame{}, 0, frame);
  std::vector<TimeNs> after_full;  // Write durations once the pty and the queue are full
  std::uint64_t first_drop = 0;
  for (int k = 0; k < 2000; ++k) {
    const TimeNs t0 = MonotonicNowNs();
    const WriteStatus st = w.Write({frame, n});
    if (first_drop > 0) after_full.push_back(MonotonicNowNs() - t0);
    if (st == WriteStatus::kDropped && first_drop == 0) first_drop = static_cast<std::uint64_t>(k);
  }
  REQUIRE(after_full.size() > 1000);
  std::sort(after_full.begin(), after_full.end());
  const TimeNs median = after_full[after_full.size() / 2];
  const TimeNs worst = after_full.back();
  const TransportStats& s = w.Stats();
  std::printf("[link] stalled pty reader: OS took %llu B, queue peak %zu B, first drop at frame %llu, "
              "%llu of 2000 frames dropped, Write when full: median %.2f us, max %.1f us\n",
              static_cast<unsigned long long>(s.bytes_out), s.max_queued_bytes,
              static_cast<unsigned long long>(first_drop), static_cast<unsigned long long>(s.frames_dropped),
              static_cast<double>(median) / 1e3, static_cast<double>(worst) / 1e3);
  CHECK(s.frames_dropped > 1000);
  CHECK(s.max_queued_bytes <= 4096);
  CHECK(s.bytes_out + w.Queued() + s.bytes_dropped == 2000 * n);  // every byte accounted for
  // A blocking write would hang here for good; these bounds leave room for a loaded CI host.
  CHECK(median < 100 * kNsPerUs);
  CHECK(worst < 100 * kNsPerMs);
  // Once the reader drains, what was sent (and queued) arrives as whole frames: no torn frame.
  FrameDecoder dec(MessageIdTable());
  std::uint8_t buf[4096];
  std::uint64_t got = 0;
  for (int k = 0; k < 200; ++k) {
    w.Flush();
    const ReadResult r = reader->Read(buf, 20 * kNsPerMs);
    if (r.status != IoStatus::kOk) {
      if (w.Queued() == 0) break;
      continue;
    }
    std::size_t fed = 0;
    while (fed < r.bytes) {
      fed += dec.Feed({buf + fed, r.bytes - fed});
      Frame f;
      for (DecodeStatus st; (st = dec.Next(f)) != DecodeStatus::kNeedMore;) got += st == DecodeStatus::kFrame;
    }
  }
  CHECK(got == 2000 - s.frames_dropped);
  CHECK(dec.Counters().bytes_discarded == 0);
}

TEST_CASE("endpoint handshake over UDP agrees, and refuses a peer with another SensorFrame",
          "[link][transport][handshake]") {
  const HandshakeParams sim_hs{.role = Role::kVehicleSim, .resend_interval_ns = 20 * kNsPerMs,
                               .timeout_ns = 2 * kNsPerSecond};
  const HandshakeParams fsw_hs{.role = Role::kFlightSw, .resend_interval_ns = 20 * kNsPerMs,
                               .timeout_ns = 2 * kNsPerSecond};
  SECTION("same build: both agree, then traffic flows") {
    UdpPair p = MakeUdpPair();
    LinkEndpoint sim(std::move(p.a), {.role = Role::kVehicleSim});
    LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
    HandshakeOutcome a;
    std::thread t([&] { a = sim.Handshake(sim_hs); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the simulator starts first
    const HandshakeOutcome b = fsw.Handshake(fsw_hs);
    t.join();
    CHECK(a.Ok());
    CHECK(b.Ok());
    CHECK(a.peer.role == 2);
    sim.Send(msg::SensorFrame{});
    const PollResult r = fsw.Poll(500 * kNsPerMs);
    CHECK(r.status == PollStatus::kMessage);
    CHECK(std::holds_alternative<msg::SensorFrame>(r.message));
  }
  SECTION("flight software with a different SensorFrame: both refuse and name it") {
    UdpPair p = MakeUdpPair();
    LinkEndpoint sim(std::move(p.a), {.role = Role::kVehicleSim});
    LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
    msg::Handshake other = MakeHandshake(fsw_hs, 0);
    other.sensor_frame_hash ^= 0x5A5A;
    other.schema_hash ^= 0x5A5A;
    HandshakeOutcome a;
    std::thread t([&] { a = sim.Handshake(sim_hs); });
    const HandshakeOutcome b = fsw.Handshake(fsw_hs, other);
    t.join();
    CHECK(a.state == HandshakeState::kRefused);
    CHECK(b.state == HandshakeState::kRefused);
    CHECK_THAT(a.reason, Catch::Contains("SensorFrame layout differs"));
    CHECK_THAT(b.reason, Catch::Contains("SensorFrame layout differs"));
    CHECK_THAT(a.reason, !Catch::Contains("ActuatorCommand"));
  }
  SECTION("nobody answers: timed out") {
    UdpPair p = MakeUdpPair();
    LinkEndpoint sim(std::move(p.a), {.role = Role::kVehicleSim});
    HandshakeParams quick = sim_hs;
    quick.timeout_ns = 100 * kNsPerMs;
    const HandshakeOutcome a = sim.Handshake(quick);
    CHECK(a.state == HandshakeState::kTimedOut);
  }
}

TEST_CASE("both sides of an agreed handshake derive one run id, and another run another",
          "[link][transport][handshake]") {
  const auto run = [] {
    UdpPair p = MakeUdpPair();
    LinkEndpoint sim(std::move(p.a), {.role = Role::kVehicleSim});
    LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
    const auto [a, b] = HandshakeBoth(sim, fsw);
    REQUIRE(a.Ok());
    REQUIRE(b.Ok());
    CHECK(a.run_id == b.run_id);
    // vehicle_sim's session id first, whichever side derives it.
    CHECK(a.run_id == fmt::format("{:08x}-{:08x}", b.peer.session_id, a.peer.session_id));
    return a.run_id;
  };
  const std::string first = run();
  CHECK(first.size() == 17);
  CHECK(first != run());  // two runs: 2^-64 of a false alarm

  // The pure derivation: one side of each role, neither id 0.
  msg::Handshake v = MakeHandshake({.role = Role::kVehicleSim}, 0);
  msg::Handshake f = MakeHandshake({.role = Role::kFlightSw}, 0);
  v.session_id = 0xabcu;
  f.session_id = 0x12345678u;
  CHECK(RunId(v, f) == "00000abc-12345678");
  CHECK(RunId(f, v) == "00000abc-12345678");
  CHECK(RunId(v, v).empty());
  f.session_id = 0;
  CHECK(RunId(v, f).empty());
}

TEST_CASE("link specs parse, and bad ones give clear errors", "[link][spec]") {
  LinkSpec s = ParseLinkSpec("udp://127.0.0.1:47000:47001", Role::kVehicleSim);
  CHECK(s.kind == LinkKind::kUdp);
  CHECK(s.local_port == 47000);
  CHECK(s.remote_port == 47001);
  s = ParseLinkSpec("udp://127.0.0.1:47000", Role::kVehicleSim);
  CHECK((s.local_port == 47000 && s.remote_port == 47001));
  s = ParseLinkSpec("udp://localhost:47000", Role::kFlightSw);
  CHECK((s.local_port == 47001 && s.remote_port == 47000));
  s = ParseLinkSpec("serial:/dev/ttyUSB0@921600", Role::kFlightSw);
  CHECK((s.kind == LinkKind::kSerial && s.device == "/dev/ttyUSB0" && s.baud == 921600));
  s = ParseLinkSpec("serial:/dev/ttyS0", Role::kFlightSw);
  CHECK(s.baud == 115200);
  CHECK(ParseLinkSpec("pty", Role::kVehicleSim).kind == LinkKind::kPtyCreate);
  s = ParseLinkSpec("pty:/dev/pts/3", Role::kFlightSw);
  CHECK((s.kind == LinkKind::kPtyOpen && s.device == "/dev/pts/3"));

  auto error_of = [](const char* text) -> std::string {
    try {
      (void)ParseLinkSpec(text, Role::kVehicleSim);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK_THAT(error_of("udp://127.0.0.1:70000:1"), Catch::Contains("--link 'udp://127.0.0.1:70000:1': local port '70000'"));
  CHECK_THAT(error_of("udp://127.0.0.1:x"), Catch::Contains("port 'x' is not an integer"));
  CHECK_THAT(error_of("udp://example.org:1:2"), Catch::Contains("not an IPv4 address"));
  CHECK_THAT(error_of("udp://127.0.0.1:5:5"), Catch::Contains("same"));
  CHECK_THAT(error_of("serial:/dev/ttyS0@12345"), Catch::Contains("baud 12345 is not a standard rate"));
  CHECK_THAT(error_of("serial:ttyS0@115200"), Catch::Contains("absolute device path"));
  CHECK_THAT(error_of("tcp://1.2.3.4:5"), Catch::Contains("unknown link"));
  CHECK_THAT(error_of("pty:"), Catch::Contains("expected pty:/dev/pts/N"));
}

TEST_CASE("opening a missing device or a busy port is a clear ConfigError", "[link][spec]") {
  auto open_error = [](const std::string& text, Role role) -> std::string {
    try {
      (void)LinkEndpoint::Open(text, {.role = role});
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK_THAT(open_error("serial:/dev/does_not_exist@115200", Role::kFlightSw),
             Catch::Contains("cannot open '/dev/does_not_exist'"));
  UdpTransport busy(UdpConfig{});
  const std::string spec = "udp://127.0.0.1:" + std::to_string(busy.LocalPort()) + ":9";
  CHECK_THAT(open_error(spec, Role::kVehicleSim), Catch::Contains("cannot bind"));
  // A created pty reports its slave for the peer.
  LinkEndpoint ep = LinkEndpoint::Open("pty", {.role = Role::kVehicleSim});
  CHECK(ep.PtySlavePath().starts_with("/dev/pts/"));
}

TEST_CASE("pty: handshake completes although the simulator starts before the peer opens the slave",
          "[link][transport][pty][handshake]") {
  LinkEndpoint sim = LinkEndpoint::Open("pty", {.role = Role::kVehicleSim});
  const std::string slave = sim.PtySlavePath();
  const HandshakeParams sim_hs{.role = Role::kVehicleSim, .resend_interval_ns = 20 * kNsPerMs,
                               .timeout_ns = 3 * kNsPerSecond};
  HandshakeOutcome a;
  std::thread t([&] { a = sim.Handshake(sim_hs); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // handshakes already written into the pty
  LinkEndpoint fsw = LinkEndpoint::Open("pty:" + slave, {.role = Role::kFlightSw});
  const HandshakeOutcome b = fsw.Handshake({.role = Role::kFlightSw, .resend_interval_ns = 20 * kNsPerMs,
                                            .timeout_ns = 3 * kNsPerSecond});
  t.join();
  CHECK(a.Ok());
  CHECK(b.Ok());
  // Lockstep traffic right after: nothing from the handshake leaks into the application.
  for (std::uint32_t k = 0; k < 100; ++k) {
    msg::SensorFrame s;
    s.step = k;
    REQUIRE(sim.Send(s) == WriteStatus::kSent);
    const AnyMessage m = Expect(fsw);
    REQUIRE(std::holds_alternative<msg::SensorFrame>(m));
    REQUIRE(std::get<msg::SensorFrame>(m).step == k);
    msg::ActuatorCommand c;
    c.step = k;
    fsw.Send(c);
    const AnyMessage back = Expect(sim);
    REQUIRE(std::get<msg::ActuatorCommand>(back).step == k);
  }
  CHECK(sim.Stats().crc_errors + fsw.Stats().crc_errors == 0);
}

TEST_CASE("link monitor: lost only after the timeout on valid frames; max inter-arrival",
          "[link][monitor]") {
  LinkMonitor m(100);
  CHECK(m.Check(1000) == PeerState::kNotYetSeen);  // never seen: the handshake timeout applies
  m.OnValidFrame(1000);
  m.OnValidFrame(1030);
  m.OnValidFrame(1100);
  CHECK(m.MaxInterarrivalNs() == 70);
  CHECK(m.Check(1200) == PeerState::kAlive);  // exactly the timeout: still alive
  CHECK(m.Check(1201) == PeerState::kLost);
  CHECK(m.Check(5000) == PeerState::kLost);
  CHECK(m.LossEvents() == 1);
  m.OnValidFrame(6000);
  CHECK(m.State() == PeerState::kAlive);
  CHECK(m.MaxInterarrivalNs() == 4900);
}

// Garbage datagrams from the peer's own address queued in front of valid frames. The
// per-period drain (Poll(0) until it returns no message, as both SVF loops do) must reach the newest
// valid frame behind them; before the fix Poll(0) gave up after one datagram of garbage, so the
// valid frames waited in the socket and every later period acted on older ones.
TEST_CASE("UDP: a period's drain reaches the newest frame behind garbage from the peer's address",
          "[link][transport][udp][latest]") {
  UdpPair p = MakeUdpPair();
  UdpTransport& peer = *p.a;  // the peer's own socket: its datagrams carry the peer's source address
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
  std::mt19937_64 rng(11);
  std::uint8_t frame[kMaxFrameSize];
  std::uint32_t step = 0;
  for (int period = 0; period < 50; ++period) {
    // 10 garbage datagrams (1x-10x the frame rate would be 1..10), some with a fake sync header,
    // then three valid frames: the newest must win, the two older ones are superseded.
    for (int g = 0; g < 10; ++g) {
      std::vector<std::uint8_t> junk(1 + rng() % 200);
      for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
      if (g % 3 == 0 && junk.size() > 8) {
        junk[0] = kSync0;
        junk[1] = kSync1;
        junk[2] = kFrameVersion;
        junk[3] = 1;
      }
      REQUIRE(peer.Write(junk) == WriteStatus::kSent);
    }
    for (int i = 0; i < 3; ++i) {
      msg::SensorFrame s;
      s.step = ++step;
      const std::size_t n = EncodeMessage(s, static_cast<std::uint16_t>(step), frame);
      REQUIRE(peer.Write({frame, n}) == WriteStatus::kSent);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // all of it is in the socket now
    // The loop of the SVF processes: drain, newest wins.
    std::optional<std::uint32_t> newest;
    int messages = 0;
    for (;;) {
      const PollResult r = fsw.Poll(0);
      if (r.status != PollStatus::kMessage) break;
      if (const auto* f = std::get_if<msg::SensorFrame>(&r.message)) newest = f->step;
      ++messages;
    }
    INFO("period " << period);
    REQUIRE(newest.has_value());
    CHECK(*newest == step);
    CHECK(messages == 3);
  }
  const LinkStats s = fsw.Stats();
  CHECK(s.foreign_datagrams == 0);  // the peer's address: not foreign, decoded and rejected
  CHECK(s.bytes_discarded > 0);
  CHECK(s.frames_in == 150);
}

TEST_CASE("UDP: DrainLatest keeps the newest frame, counts the superseded ones, and bounds a flood",
          "[link][transport][udp][latest]") {
  UdpPair p = MakeUdpPair();
  UdpTransport& peer = *p.a;
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw, .drain_budget_bytes = 4096});
  std::uint8_t frame[kMaxFrameSize];
  for (std::uint32_t k = 1; k <= 5; ++k) {
    msg::SensorFrame s;
    s.step = k;
    peer.Write({frame, EncodeMessage(s, static_cast<std::uint16_t>(k), frame)});
  }
  msg::ActuatorCommand c;
  c.step = 99;
  peer.Write({frame, EncodeMessage(c, 6, frame)});
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  DrainResult d = fsw.DrainLatest();
  CHECK(d.status == PollStatus::kMessage);
  REQUIRE(d.frame.has_value());
  CHECK(d.frame->step == 5);
  REQUIRE(d.command.has_value());
  CHECK(d.command->step == 99);
  CHECK(d.superseded == 4);
  CHECK(fsw.Stats().frames_superseded == 4);
  d = fsw.DrainLatest();  // nothing left
  CHECK(d.status == PollStatus::kTimeout);
  CHECK(!d.frame.has_value());
  // A flood of 100 kB of garbage: one drain stops at the budget (bounded time), the next ones
  // continue, and the frame behind the flood is found.
  std::vector<std::uint8_t> junk(1000, 0x55);
  for (int i = 0; i < 100; ++i) peer.Write(junk);
  msg::SensorFrame s;
  s.step = 7;
  peer.Write({frame, EncodeMessage(s, 7, frame)});
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  int drains = 0;
  do {
    d = fsw.DrainLatest();
    ++drains;
  } while (!d.frame && drains < 100);
  REQUIRE(d.frame.has_value());
  CHECK(d.frame->step == 7);
  CHECK(drains > 1);
  CHECK(fsw.Stats().drain_budget_hits > 0);
}

TEST_CASE("UDP: DrainLatest keeps the highest step, not the last arrival; replays and steps beyond the bound lose",
          "[link][transport][udp][latest]") {
  UdpPair p = MakeUdpPair();
  UdpTransport& peer = *p.a;
  LinkEndpoint sim(std::move(p.b), {.role = Role::kVehicleSim});
  std::uint8_t frame[kMaxFrameSize];
  auto command = [&](std::uint32_t step, std::uint16_t seq) {
    msg::ActuatorCommand c;
    c.step = step;
    c.thrust_cmd_N = step;
    return std::vector<std::uint8_t>(frame, frame + EncodeMessage(c, seq, frame));
  };
  // The command of step 813, then the one of step 811 re-sent with its own (old) sequence number,
  // then again re-encoded with a fresh one, then one for a frame not sent yet (step 900).
  const auto c811 = command(811, 1);
  peer.Write(command(812, 2));
  peer.Write(command(813, 3));
  peer.Write(c811);               // an exact replay: its sequence number is behind, not seen here
  peer.Write(command(811, 4));    // re-sequenced: a new number, an old step
  peer.Write(command(900, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const DrainResult d = sim.DrainLatest(820);
  REQUIRE(d.command.has_value());
  CHECK(d.command->step == 813);
  CHECK(d.superseded == 1);    // 812 by 813
  CHECK(d.out_of_order == 2);  // the two 811s
  CHECK(d.beyond_step == 1);   // 900
  // The same bytes once more: the sequence number was seen, dropped before any step is looked at.
  peer.Write(command(813, 3));
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const DrainResult again = sim.DrainLatest(820);
  CHECK_FALSE(again.command.has_value());
  const LinkStats s = sim.Stats();
  CHECK(s.frames_duplicate == 1);
  CHECK(s.frames_late == 1);  // sequence 1 after 3: reordered, delivered, not lost
  CHECK(s.frames_lost == 0);
  CHECK(s.drain_out_of_order == 2);
  CHECK(s.drain_beyond_step == 1);
}

TEST_CASE("UDP: the end of the run survives a later frame in the same drain", "[link][transport][udp][latest]") {
  UdpPair p = MakeUdpPair();
  UdpTransport& peer = *p.a;
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
  std::uint8_t frame[kMaxFrameSize];
  msg::SensorFrame end;
  end.step = 3001;
  end.end_of_run = 1;
  peer.Write({frame, EncodeMessage(end, 1, frame)});
  msg::SensorFrame later;
  later.step = 3400;  // a frame of another run, behind the end
  peer.Write({frame, EncodeMessage(later, 2, frame)});
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const DrainResult d = fsw.DrainLatest();
  REQUIRE(d.end_of_run_step.has_value());
  CHECK(*d.end_of_run_step == 3001);
  REQUIRE(d.frame.has_value());
  CHECK(d.frame->step == 3400);
}

TEST_CASE("a frame rejected for a bad value does not move the sequence count", "[link][transport][udp]") {
  UdpPair p = MakeUdpPair();
  UdpTransport& peer = *p.a;
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
  std::uint8_t frame[kMaxFrameSize];
  msg::SensorFrame s;
  for (std::uint16_t q = 0; q < 3; ++q) peer.Write({frame, EncodeMessage(s, q, frame)});
  // A command with engine request 9 (no such request), a valid CRC and sequence number 100.
  msg::ActuatorCommand c;
  const std::size_t n = EncodeMessage(c, 100, frame);
  frame[kHeaderSize + 40] = 9;  // the engine field: after t_ns and four doubles
  REQUIRE(FixUpCrc({frame, n}));
  peer.Write({frame, n});
  for (std::uint16_t q = 3; q < 6; ++q) peer.Write({frame, EncodeMessage(s, q, frame)});
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  (void)fsw.DrainLatest();
  const LinkStats st = fsw.Stats();
  CHECK(st.bad_value == 1);
  CHECK(st.frames_in == 6);
  CHECK(st.frames_lost == 0);
  CHECK(st.sequence_gaps == 0);
}

TEST_CASE("after the agreement a flood of the peer's Handshakes draws at most one answer per interval",
          "[link][transport][handshake]") {
  const HandshakeParams fsw_hs = QuickHandshake(Role::kFlightSw);
  UdpPair p = MakeUdpPair();
  LinkEndpoint sim(std::move(p.a), {.role = Role::kVehicleSim});
  LinkEndpoint fsw(std::move(p.b), {.role = Role::kFlightSw});
  const auto [a, b] = HandshakeBoth(sim, fsw);
  REQUIRE(a.Ok());
  REQUIRE(b.Ok());
  (void)sim.DrainLatest();  // whatever the handshake left
  const std::uint64_t before = sim.Stats().handshake_replies;
  // 200 Handshakes saying "not got yours" within a few milliseconds.
  const msg::Handshake h = MakeHandshake(fsw_hs, 0);
  for (int i = 0; i < 200; ++i) fsw.Send(h);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  (void)sim.DrainLatest();
  CHECK(sim.Stats().handshake_replies - before <= 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(110));
  fsw.Send(h);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  (void)sim.DrainLatest();
  CHECK(sim.Stats().handshake_replies - before <= 2);
  CHECK(sim.Stats().handshake_replies - before >= 1);
}
