// Which sensor frames flight_sw acts on: never an older one, never one from further ahead than the
// simulator can be, and the end of the run only from this run.
#include <catch2/catch.hpp>

#include "link/frame_freshness.hpp"

using namespace fsvf;
using namespace fsvf::link;

namespace {
constexpr TimeNs kDt = 10 * kNsPerMs;
}

TEST_CASE("real time: newer frames within the elapsed time are taken, older ones never", "[link][freshness]") {
  FrameFreshness f(FrameSchedule::kRealtime, kDt, 0);
  CHECK(f.MaxPlausibleStep(0) == kStepSlackPeriods);
  CHECK(f.OnFrame(0, 1 * kNsPerMs) == FrameVerdict::kNew);
  CHECK(f.OnFrame(1, 11 * kNsPerMs) == FrameVerdict::kNew);
  CHECK(f.OnFrame(1, 12 * kNsPerMs) == FrameVerdict::kOld);  // the same frame again
  CHECK(f.OnFrame(0, 13 * kNsPerMs) == FrameVerdict::kOld);  // an older one (replayed, reordered)
  CHECK(f.OnFrame(4, 31 * kNsPerMs) == FrameVerdict::kNew);  // two lost on the way: fine
  CHECK(f.LastStep() == 4u);
  // 20 ms after step 4: at most 4 + 2 + slack.
  CHECK(f.MaxPlausibleStep(51 * kNsPerMs) == 4 + 2 + kStepSlackPeriods);
  CHECK(f.OnFrame(4 + 2 + kStepSlackPeriods + 1, 51 * kNsPerMs) == FrameVerdict::kFuture);
  CHECK(f.OnFrame(4 + 2 + kStepSlackPeriods, 51 * kNsPerMs) == FrameVerdict::kNew);
}

TEST_CASE("real time: frames of another run 300 steps ahead are not acted on, after a long gap they are",
          "[link][freshness]") {
  FrameFreshness f(FrameSchedule::kRealtime, kDt, 0);
  TimeNs t = 0;
  for (std::uint32_t k = 0; k <= 990; ++k, t += kDt) REQUIRE(f.OnFrame(k, t) == FrameVerdict::kNew);
  CHECK(f.OnFrame(990 + 300, t) == FrameVerdict::kFuture);
  CHECK(f.LastStep() == 990u);  // untouched: the genuine next frame is still taken
  CHECK(f.OnFrame(991, t) == FrameVerdict::kNew);
  // The simulator's frames after a 2 s partition: 200 steps on, 2 s later: genuine.
  CHECK(f.OnFrame(1191, t + 2 * kNsPerSecond) == FrameVerdict::kNew);
  // A first frame far ahead of the start (another run still sending): not acted on.
  FrameFreshness g(FrameSchedule::kRealtime, kDt, 0);
  CHECK(g.OnFrame(3000, 5 * kNsPerMs) == FrameVerdict::kFuture);
  CHECK(g.OnFrame(0, 6 * kNsPerMs) == FrameVerdict::kNew);
}

TEST_CASE("the end of the run: only this run's (newer than every frame acted on)", "[link][freshness]") {
  FrameFreshness f(FrameSchedule::kRealtime, kDt, 0);
  TimeNs t = 0;
  for (std::uint32_t k = 0; k <= 992; ++k, t += kDt) REQUIRE(f.OnFrame(k, t) == FrameVerdict::kNew);
  CHECK_FALSE(f.EndsRun(500, t));        // a previous, shorter run's end
  CHECK_FALSE(f.EndsRun(992, t));        // not newer than the frame acted on
  CHECK_FALSE(f.EndsRun(992 + 300, t));  // a previous, longer run's end
  CHECK(f.EndsRun(993, t));              // the simulator's: the step after its last frame
  // Lockstep: the step after the last frame answered, or after the one the simulator gave up on.
  FrameFreshness l(FrameSchedule::kLockstep, kDt, 0);
  for (std::uint32_t k = 0; k <= 10; ++k) REQUIRE(l.OnFrame(k, 0) == FrameVerdict::kNew);
  CHECK(l.EndsRun(11, 0));
  CHECK(l.EndsRun(12, 0));
  CHECK_FALSE(l.EndsRun(13, 0));
  CHECK_FALSE(l.EndsRun(10, 0));
  CHECK_FALSE(l.EndsRun(3, 0));
}

TEST_CASE("lockstep: exactly the next step; the one before is a re-send; a replay takes any newer",
          "[link][freshness]") {
  FrameFreshness l(FrameSchedule::kLockstep, kDt, 0);
  CHECK(l.OnFrame(5, 0) == FrameVerdict::kFuture);  // the first frame is step 0
  CHECK(l.OnFrame(0, 0) == FrameVerdict::kNew);
  CHECK(l.OnFrame(0, 0) == FrameVerdict::kRepeat);
  CHECK(l.OnFrame(1, 0) == FrameVerdict::kNew);
  CHECK(l.OnFrame(3, 0) == FrameVerdict::kFuture);
  CHECK(l.OnFrame(0, 0) == FrameVerdict::kOld);
  CHECK(l.OnFrame(2, 0) == FrameVerdict::kNew);
  FrameFreshness r(FrameSchedule::kReplay, kDt, 0);
  CHECK(r.OnFrame(7, 0) == FrameVerdict::kNew);
  CHECK(r.OnFrame(9, 0) == FrameVerdict::kNew);
  CHECK(r.OnFrame(8, 0) == FrameVerdict::kOld);
  CHECK(r.EndsRun(10, 0));
  CHECK_FALSE(r.EndsRun(9, 0));
}
