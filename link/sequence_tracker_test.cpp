// Sequence numbers: loss, late (reordered), duplicate and implausible frames are different facts.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "link/sequence_tracker.hpp"

using namespace fsvf::link;

namespace {
SequenceCounters Feed(const std::vector<int>& seqs, std::vector<SequenceVerdict>* verdicts = nullptr) {
  SequenceTracker t;
  for (const int s : seqs) {
    const SequenceVerdict v = t.OnFrame(static_cast<std::uint16_t>(s));
    if (verdicts != nullptr) verdicts->push_back(v);
  }
  return t.Counters();
}
}  // namespace

TEST_CASE("sequence: in order, a gap counts lost, wrap-around is in order", "[link][sequence]") {
  std::vector<SequenceVerdict> v;
  const SequenceCounters c = Feed({65534, 65535, 0, 3, 4, 10}, &v);  // wraps, gaps of 2 and 5
  CHECK(v == std::vector<SequenceVerdict>{SequenceVerdict::kFirst, SequenceVerdict::kNext, SequenceVerdict::kNext,
                                          SequenceVerdict::kNext, SequenceVerdict::kNext, SequenceVerdict::kNext});
  CHECK(c.gaps == 2);
  CHECK(c.expected == 13);  // 65534 .. 10
  CHECK(c.received == 6);
  CHECK(c.Lost() == 7);
  CHECK(c.late == 0);
  CHECK(c.duplicates == 0);
}

TEST_CASE("sequence: a frame that comes late fills its gap (reordering is not loss)", "[link][sequence]") {
  std::vector<SequenceVerdict> v;
  const SequenceCounters c = Feed({0, 1, 3, 2, 4, 6, 5}, &v);
  CHECK(v[3] == SequenceVerdict::kLate);
  CHECK(v[6] == SequenceVerdict::kLate);
  CHECK(c.Lost() == 0);
  CHECK(c.late == 2);
  CHECK(c.received == 7);
  // 10 % of adjacent pairs swapped over 3000 frames: nothing lost (it used to read 15.8 % lost).
  std::mt19937_64 rng(4);
  std::vector<int> s(3000);
  for (int i = 0; i < 3000; ++i) s[static_cast<std::size_t>(i)] = i;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (rng() % 10 == 0) {
      std::swap(s[i], s[i + 1]);
      ++i;
    }
  }
  const SequenceCounters sw = Feed(s);
  CHECK(sw.Lost() == 0);
  CHECK(sw.late > 250);
  CHECK(sw.received == 3000);
}

TEST_CASE("sequence: a replayed number is a duplicate, dropped and not counted received", "[link][sequence]") {
  std::vector<SequenceVerdict> v;
  const SequenceCounters c = Feed({0, 1, 2, 3, 1, 4, 4}, &v);
  CHECK(v[4] == SequenceVerdict::kDuplicate);
  CHECK(v[6] == SequenceVerdict::kDuplicate);
  CHECK_FALSE(Delivered(SequenceVerdict::kDuplicate));
  CHECK(c.duplicates == 2);
  CHECK(c.received == 5);
  CHECK(c.Lost() == 0);
}

TEST_CASE("sequence: a forged jump or a frame of long ago is implausible and costs nothing",
          "[link][sequence]") {
  // One valid-looking frame 30000 ahead among 3000 genuine ones (it used to read 90.8 % lost).
  std::vector<int> s;
  s.reserve(3001);
  for (int i = 0; i < 3000; ++i) {
    s.push_back(i);
    if (i == 1000) s.push_back(31000);
  }
  std::vector<SequenceVerdict> v;
  SequenceCounters c = Feed(s, &v);
  CHECK(v[1001] == SequenceVerdict::kImplausible);
  CHECK(c.implausible == 1);
  CHECK(c.Lost() == 0);
  CHECK(c.received == 3000);
  // One frame 5 s old (500 frames at 100 Hz) re-sent (it used to read 14.1 % lost).
  s.clear();
  for (int i = 0; i < 3000; ++i) {
    s.push_back(i);
    if (i == 1500) s.push_back(1000);
  }
  c = Feed(s);
  CHECK(c.implausible == 1);
  CHECK(c.Lost() == 0);
  CHECK(c.resets == 0);
  // The window's edges: 128 ahead is the next frame (127 lost), 129 is implausible; 127 behind is
  // late (not seen), 128 behind is implausible.
  CHECK(Feed({0, 128}).Lost() == 127);
  CHECK(Feed({0, 129}).implausible == 1);
  std::vector<int> back;
  for (int i = 0; i <= 200; ++i) {
    if (i != 73) back.push_back(i);
  }
  back.push_back(73);  // 127 behind the newest (200): late
  back.push_back(72);  // 128 behind: beyond the window
  v.clear();
  c = Feed(back, &v);
  CHECK(v[v.size() - 2] == SequenceVerdict::kLate);
  CHECK(v.back() == SequenceVerdict::kImplausible);
}

TEST_CASE("sequence: two frames in a row after a jump restart the count (a peer that restarted)",
          "[link][sequence]") {
  std::vector<SequenceVerdict> v;
  const SequenceCounters c = Feed({500, 501, 502, 7, 8, 9}, &v);
  CHECK(v[3] == SequenceVerdict::kImplausible);
  CHECK(v[4] == SequenceVerdict::kFirst);
  CHECK(v[5] == SequenceVerdict::kNext);
  CHECK(c.resets == 1);
  CHECK(c.Lost() == 0);
  // Two implausible frames that do not follow each other restart nothing.
  v.clear();
  const SequenceCounters d = Feed({0, 1, 2, 5000, 9000, 3}, &v);
  CHECK(v[4] == SequenceVerdict::kImplausible);
  CHECK(v[5] == SequenceVerdict::kNext);
  CHECK(d.resets == 0);
  CHECK(d.implausible == 2);
  // A reset of the tracker (new handshake, peer lost) forgets the numbers, not the counters.
  SequenceTracker t;
  t.OnFrame(10);
  t.OnFrame(11);
  t.Reset();
  CHECK(t.OnFrame(0) == SequenceVerdict::kFirst);
  CHECK(t.Counters().received == 3);
}
