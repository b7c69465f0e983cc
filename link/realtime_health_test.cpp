// Command age, stale commands, hold and the validity limits (pure), and link recordings.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <catch2/catch.hpp>

#include "common/config/config_node.hpp"
#include "link/link_endpoint.hpp"
#include "link/link_recording.hpp"
#include "link/realtime_health.hpp"
#include "link/test_messages.hpp"

using namespace fsvf;
using namespace fsvf::link;

TEST_CASE("command age: on time, late, stale never applied, the held command ages until invalid",
          "[link][health]") {
  const ValidityLimits lim;  // stale > 3, invalid > 10
  CommandAgeTracker t(lim);
  // Before the first command nothing is held and nothing is judged (vehicle on the pad).
  for (std::uint32_t k = 0; k < 30; ++k) CHECK(t.OnRelease(k, std::nullopt) == CommandDecision::kNone);
  CHECK_FALSE(t.Exceeded());
  CHECK(t.Stats().held == 0);
  CHECK(t.Stats().periods == 0);
  CHECK(t.OnRelease(30, 30) == CommandDecision::kApply);      // age 0
  CHECK(t.OnRelease(32, 31) == CommandDecision::kApply);      // age 1: on time
  CHECK(t.OnRelease(35, 33) == CommandDecision::kApplyLate);  // age 2: late, applied
  CHECK(t.OnRelease(39, 36) == CommandDecision::kApplyLate);  // age 3: late, applied
  CHECK(t.OnRelease(44, 40) == CommandDecision::kStale);      // age 4: stale, held instead
  CHECK(t.OnRelease(45, 50) == CommandDecision::kStale);      // from the future (corrupt step): never applied
  CHECK(t.AgePeriods() == 9);                                 // the command of step 36 is still in effect
  CHECK(t.Stats().late == 2);
  CHECK(t.Stats().stale == 2);
  CHECK(t.Stats().held == 2);
  t.OnRelease(46, std::nullopt);
  CHECK(t.AgePeriods() == 10);
  CHECK_FALSE(t.Exceeded());                                  // 10 is the limit itself
  t.OnRelease(47, std::nullopt);
  CHECK(t.Exceeded());                                        // 11 > 10: run invalid
  CHECK(t.Stats().max_age_periods == 11);
  CHECK(t.OnRelease(48, 47) == CommandDecision::kApply);      // a fresh one resets the age
  CHECK_FALSE(t.Exceeded());
  // Quantiles of the applied ages {0, 1, 2, 3, 1}: nearest rank.
  CHECK(t.Stats().applied == 5);
  CHECK(t.Stats().Quantile(0.5) == 1u);
  CHECK(t.Stats().Quantile(0.99) == 3u);
  CHECK(t.Stats().Quantile(1.0) == 3u);
  CHECK_FALSE(CommandAgeStats{}.Quantile(0.5).has_value());  // no command: null, never 0
}

TEST_CASE("a command not newer than the one in effect is never applied (replay, reordering)",
          "[link][health]") {
  CommandAgeTracker t(ValidityLimits{});
  CHECK(t.OnRelease(100, 99) == CommandDecision::kApply);
  CHECK(t.OnRelease(101, 100) == CommandDecision::kApply);
  // The command answering step 98 arrives after the one for 100 (a replay 20 ms old, or a datagram
  // overtaken on the way): its age (3) would be acceptable, its order is not.
  CHECK(t.OnRelease(102, 98) == CommandDecision::kOld);
  CHECK(t.OnRelease(103, 100) == CommandDecision::kOld);  // the one in effect, again
  CHECK(t.AppliedStep() == 100u);
  CHECK(t.AgePeriods() == 3);
  CHECK(t.OnRelease(104, 101) == CommandDecision::kApplyLate);  // newer: applied (age 3)
  CHECK(t.Stats().old == 2);
  CHECK(t.Stats().held == 2);
  CHECK(t.Stats().applied == 3);
}

TEST_CASE("frame loss fraction: judged from 100 frames on", "[link][health]") {
  const ValidityLimits lim;
  CHECK_FALSE(FrameLossFraction(50, 49, lim).has_value());
  CHECK(FrameLossFraction(95, 4, lim) == std::nullopt);
  CHECK(*FrameLossFraction(95, 5, lim) == Approx(0.05));
  CHECK(*FrameLossFraction(1000, 0, lim) == 0.0);
}

namespace {
/// The simulator's view after `periods` releases with one command each, `held` of them (from the
/// start) flown on a command `hold` periods old.
HealthObservation SimObservation(const CommandAgeTracker& t, std::uint32_t k) {
  HealthObservation o;
  o.loop_name = "the simulator loop";
  o.inbound_name = "commands";
  o.commands = &t;
  o.step = k;
  o.since_fresh_command_ns = 0;
  return o;
}
/// Releases with holds of `hold` periods (hold - 1 periods without a fresh command, then one) until
/// `held_old` periods flew on a command older than kHeldAgePeriods, then on-time commands up to `total`.
std::uint32_t Fly(CommandAgeTracker& t, std::uint32_t hold, std::uint64_t held_old, std::uint32_t total) {
  std::uint32_t k = 0;
  t.OnRelease(k, k);
  while (t.Stats().held_old < held_old) {
    ++k;
    t.OnRelease(k, (k % hold == 0) ? std::optional<std::uint32_t>(k) : std::nullopt);
  }
  while (t.Stats().periods < total) {
    ++k;
    t.OnRelease(k, k);
  }
  return k;
}
}  // namespace

TEST_CASE("validity: the stall limit is 500 ms by default, 500 valid and 501 invalid", "[link][health]") {
  const ValidityLimits lim;
  HealthObservation o;
  o.loop_name = "the G&C task";
  o.max_wakeup_late_ns = 500 * kNsPerMs;
  CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
  o.max_wakeup_late_ns = 501 * kNsPerMs;
  const auto inv = JudgeRealtimeHealth(o, lim);
  REQUIRE(inv.has_value());
  CHECK(inv->kind == run::InvalidKind::kStalled);
  CHECK(inv->reason == "stalled: the G&C task woke 501 ms late (limit 500 ms)");
  // The own stall comes first: it is the cause of whatever the link then saw.
  o.peer = PeerEnd::kLost;
  CHECK(JudgeRealtimeHealth(o, lim)->kind == run::InvalidKind::kStalled);
  o.max_wakeup_late_ns = 0;
  CHECK(JudgeRealtimeHealth(o, lim)->kind == run::InvalidKind::kPeerLost);
}

TEST_CASE("validity: frame loss limit 5 % of the expected frames, judged at the end", "[link][health]") {
  const ValidityLimits lim;
  HealthObservation o;
  o.inbound_name = "sensor frames";
  o.frames_received = 950;
  o.frames_lost = 50;  // 5.0 %: the limit itself
  o.whole_run = true;
  CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
  o.frames_received = 940;
  o.frames_lost = 60;  // 6 %
  const auto inv = JudgeRealtimeHealth(o, lim);
  REQUIRE(inv.has_value());
  CHECK(inv->kind == run::InvalidKind::kFrameLoss);
  CHECK(inv->reason == "link: 6.0 % of the sensor frames lost (limit 5.0 %)");
  o.whole_run = false;  // during the run the fraction is not judged yet
  CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
  o.whole_run = true;
  o.frames_received = 90;  // 99 frames: not judged at all
  o.frames_lost = 9;
  CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
}

TEST_CASE("validity: periods on a held command, at most 5 % of the run and 50 of any 100", "[link][health]") {
  const ValidityLimits lim;
  SECTION("whole run: 5 % valid, 6 % invalid") {
    CommandAgeTracker t(lim);
    std::uint32_t k = Fly(t, 5, 50, 1000);  // holds of 5 periods: 2 of each flown on a 3- and 4-period old command
    CHECK(t.Stats().held_old == 50);
    CHECK(t.Stats().periods == 1000);
    HealthObservation o = SimObservation(t, k);
    CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
    o.whole_run = true;
    CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
    CommandAgeTracker u(lim);
    k = Fly(u, 5, 60, 1000);
    o = SimObservation(u, k);
    CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());  // not judged before the end
    o.whole_run = true;
    const auto inv = JudgeRealtimeHealth(o, lim);
    REQUIRE(inv.has_value());
    CHECK(inv->kind == run::InvalidKind::kCommandsHeld);
    CHECK(inv->reason == "commands held: 6.0 % of the periods flown on a command older than 2 periods "
                         "(60 of 1000; limit 5.0 %)");
  }
  SECTION("window: 50 of 100 valid, 51 invalid at once") {
    // Holds of 10 periods (each under the command-age limit): 7 periods of every 10 on a command
    // 3..9 periods old.
    CommandAgeTracker t(lim);
    std::uint32_t k = Fly(t, 10, 50, 0);
    CHECK(t.Stats().held_old_max_in_window == 50);
    CHECK_FALSE(JudgeRealtimeHealth(SimObservation(t, k), lim).has_value());
    while (t.Stats().held_old_max_in_window == 50) {
      ++k;
      t.OnRelease(k, (k % 10 == 0) ? std::optional<std::uint32_t>(k) : std::nullopt);
    }
    REQUIRE(t.Stats().held_old_max_in_window == 51);
    const auto inv = JudgeRealtimeHealth(SimObservation(t, k), lim);
    REQUIRE(inv.has_value());
    CHECK(inv->kind == run::InvalidKind::kCommandsHeld);
  }
  SECTION("a one-period hold is release jitter, never counted") {
    CommandAgeTracker t(lim);
    for (std::uint32_t k = 0; k < 1000; ++k) t.OnRelease(k, (k % 2 == 0) ? std::optional<std::uint32_t>(k) : std::nullopt);
    CHECK(t.Stats().held == 500);
    CHECK(t.Stats().held_old == 0);
    HealthObservation o = SimObservation(t, 999);
    o.whole_run = true;
    CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
  }
}

TEST_CASE("validity: command age over 10 periods, and no command for the peer timeout", "[link][health]") {
  const ValidityLimits lim;
  CommandAgeTracker t(lim);
  t.OnRelease(0, 0);
  for (std::uint32_t k = 1; k <= 10; ++k) t.OnRelease(k, std::nullopt);
  HealthObservation o = SimObservation(t, 10);
  CHECK_FALSE(JudgeRealtimeHealth(o, lim).has_value());
  t.OnRelease(11, std::nullopt);
  o.step = 11;
  const auto inv = JudgeRealtimeHealth(o, lim);
  REQUIRE(inv.has_value());
  CHECK(inv->kind == run::InvalidKind::kCommandAge);
  CHECK(inv->reason == "command age 11 periods at step 11 (limit 10): no fresh command from flight_sw in time");
  CommandAgeTracker u(lim);
  o = SimObservation(u, 0);
  o.peer_timeout_ns = 30 * kNsPerSecond;
  o.since_fresh_command_ns = 30 * kNsPerSecond + 1;
  const auto none = JudgeRealtimeHealth(o, lim);
  REQUIRE(none.has_value());
  CHECK(none->kind == run::InvalidKind::kNoCommand);
  CHECK(none->reason == "link: no command for 30 s");
}

TEST_CASE("a link recording replays its bytes exactly, bad files are clear errors", "[link][recording]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "fsvf_link_recording_test";
  fs::create_directories(dir);
  const std::string path = (dir / "a.rec").string();
  std::mt19937_64 rng(3);
  std::vector<std::vector<std::uint8_t>> chunks;
  {
    LinkRecordWriter w(path, 2);
    for (int i = 0; i < 200; ++i) {
      std::vector<std::uint8_t> c(1 + rng() % 300);
      for (auto& b : c) b = static_cast<std::uint8_t>(rng());
      w.Append(1000 + i * 10, c);
      chunks.push_back(c);
    }
    CHECK(w.Close());
    CHECK(w.Chunks() == 200);
  }
  const Recording r = ReadRecording(path);
  CHECK(r.role == 2);
  CHECK_FALSE(r.truncated);
  REQUIRE(r.chunks.size() == chunks.size());
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    CHECK(r.chunks[i].bytes == chunks[i]);
    CHECK(r.chunks[i].t_ns == static_cast<TimeNs>(i) * 10);  // relative to the first chunk
  }
  // Through the transport: the same bytes in the same order, then the end.
  ReplayTransport t(r, "replay");
  std::vector<std::uint8_t> all, want;
  for (const auto& c : chunks) want.insert(want.end(), c.begin(), c.end());
  std::array<std::uint8_t, 128> buf{};  // smaller than some chunks: they are split, never lost
  for (;;) {
    const ReadResult rr = t.Read(buf, 0);
    if (rr.status != IoStatus::kOk) {
      CHECK(rr.status == IoStatus::kPeerClosed);
      break;
    }
    all.insert(all.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(rr.bytes));
  }
  CHECK(all == want);
  // Cut inside a chunk: the whole chunks before it, flagged.
  {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream cut(dir / "cut.rec", std::ios::binary);
    cut.write(data.data(), static_cast<std::streamsize>(data.size() - 5));
  }
  const Recording c = ReadRecording((dir / "cut.rec").string());
  CHECK(c.truncated);
  CHECK(c.chunks.size() == 199);
  {
    std::ofstream bad(dir / "bad.rec");
    bad << "not a recording at all";
  }
  CHECK_THROWS_WITH(ReadRecording((dir / "bad.rec").string()), Catch::Contains("not a link recording"));
  CHECK_THROWS_WITH(ReadRecording((dir / "missing.rec").string()), Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(LinkRecordWriter((dir / "no/such/dir/x.rec").string(), 1),
                    Catch::Contains("--record-link") && Catch::Contains("cannot create"));
  fs::remove_all(dir);
}

TEST_CASE("an endpoint records what it receives and a replay endpoint delivers the same messages",
          "[link][recording]") {
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / "fsvf_link_endpoint_rec.rec";
  std::mt19937_64 rng(9);
  std::vector<msg::SensorFrame> sent;
  {
    // A replay transport as the live link too: the recording of a recording must be identical.
    Recording live;
    std::uint8_t frame[kMaxFrameSize];
    for (std::uint16_t k = 0; k < 100; ++k) {
      const msg::SensorFrame s = testing::RandomSensorFrame(rng);
      sent.push_back(s);
      const std::size_t n = EncodeMessage(s, k, frame);
      live.chunks.push_back({k, std::vector<std::uint8_t>(frame, frame + n)});
    }
    LinkEndpoint ep(std::make_unique<ReplayTransport>(live, "live"), {.role = Role::kFlightSw});
    LinkRecordWriter w(path.string(), 2);
    ep.SetRecorder(&w);
    for (const auto& s : sent) {
      const PollResult r = ep.Poll(0);
      REQUIRE(r.status == PollStatus::kMessage);
      CHECK(testing::BitEqual(r.message, AnyMessage{s}));
    }
    CHECK(w.Close());
  }
  LinkEndpoint rep(std::make_unique<ReplayTransport>(ReadRecording(path.string()), "replay"),
                   {.role = Role::kFlightSw});
  for (const auto& s : sent) {
    const PollResult r = rep.Poll(0);
    REQUIRE(r.status == PollStatus::kMessage);
    CHECK(testing::BitEqual(r.message, AnyMessage{s}));
  }
  CHECK(rep.Poll(0).status == PollStatus::kPeerClosed);
  fs::remove(path);
}

TEST_CASE("the first handshake of a recording is found behind garbage (a replay agrees on its mode)",
          "[link][recording]") {
  Recording r;
  r.chunks.push_back({0, {0xA5, 0x5A, 0x01, 0x03, 0x00, 0x00, 0x10, 0x00, 1, 2, 3}});  // a fake header
  std::array<std::uint8_t, 2 * kMaxFrameSize> frame{};
  CHECK_FALSE(FirstHandshake(r).has_value());
  HandshakeParams hp;
  hp.role = Role::kVehicleSim;
  hp.mode = RunMode::kRealtime;
  const msg::Handshake h = MakeHandshake(hp, 0);
  const std::size_t n = EncodeMessage(h, 0, std::span<std::uint8_t>(frame));
  // Split across two chunks, after a SensorFrame.
  const std::size_t m = EncodeMessage(msg::SensorFrame{}, 1, std::span<std::uint8_t>(frame).subspan(n));
  std::vector<std::uint8_t> all(frame.begin() + static_cast<std::ptrdiff_t>(n),
                                frame.begin() + static_cast<std::ptrdiff_t>(n + m));
  all.insert(all.end(), frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(n));
  r.chunks.push_back({1, std::vector<std::uint8_t>(all.begin(), all.begin() + 100)});
  r.chunks.push_back({2, std::vector<std::uint8_t>(all.begin() + 100, all.end())});
  const auto got = FirstHandshake(r);
  REQUIRE(got.has_value());
  CHECK(got->mode == static_cast<std::uint8_t>(RunMode::kRealtime));
  CHECK(got->role == h.role);
}
