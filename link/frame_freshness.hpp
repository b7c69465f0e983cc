#pragma once
// Which SensorFrames flight_sw acts on (pure: steps and times are inputs).
//
// The simulator numbers its frames 0, 1, 2, ... (`step`) and ends the run with an end_of_run frame
// whose step follows the last frame it sent. A frame flight_sw must never act on:
//   - one not newer than the frame it acted on last (a replay, a datagram overtaken on the way);
//   - in real time, one from further ahead than the simulator can have got since (a frame of
//     another run, a forged step): at most one step per period of the elapsed time, plus
//     kStepSlackPeriods;
//   - in lockstep, any but the next step (the one before it is a re-send: answered again, no step).
// An end_of_run frame obeys the same rules, so that another run's end cannot stop this one.
// A replay (flight_sw --replay) feeds every recorded frame in order, whatever the recorded gaps:
// it only needs frames newer than the last one.
#include <cstdint>
#include <optional>

#include "common/time/time.hpp"

namespace fsvf::link {

/// Real time: steps a genuine frame can be ahead of the elapsed time (release jitter, the start-up).
inline constexpr std::uint32_t kStepSlackPeriods = 10;

enum class FrameVerdict : std::uint8_t {
  kNew,     ///< act on it
  kRepeat,  ///< lockstep: the frame already answered, sent again (answer it again, do not step)
  kOld,     ///< not newer than the last one acted on: skip
  kFuture,  ///< further ahead than the simulator can be: skip
};

enum class FrameSchedule : std::uint8_t {
  kRealtime,  ///< any newer frame that elapsed time allows
  kLockstep,  ///< exactly the next step
  kReplay,    ///< any newer frame
};

class FrameFreshness {
 public:
  /// start_ns: when the link came up (the simulator's step 0 is sent after its handshake).
  FrameFreshness(FrameSchedule schedule, TimeNs period_ns, TimeNs start_ns)
      : schedule_(schedule), period_ns_(period_ns > 0 ? period_ns : 1), start_ns_(start_ns) {}

  /// The verdict on a frame of `step` received at `now_ns`; a kNew frame becomes the last one.
  FrameVerdict OnFrame(std::uint32_t step, TimeNs now_ns) {
    const FrameVerdict v = Judge(step, now_ns, false);
    if (v == FrameVerdict::kNew) {
      have_last_ = true;
      last_step_ = step;
      last_ns_ = now_ns;
    }
    return v;
  }
  /// Whether an end_of_run frame of `step` ends this run (newer than every frame acted on, and
  /// within what the simulator can have sent; in lockstep it follows the last frame or the one before).
  [[nodiscard]] bool EndsRun(std::uint32_t step, TimeNs now_ns) const {
    return Judge(step, now_ns, true) == FrameVerdict::kNew;
  }
  /// Real time: the highest step a genuine frame can have at now_ns.
  [[nodiscard]] std::uint32_t MaxPlausibleStep(TimeNs now_ns) const {
    const TimeNs since = now_ns - (have_last_ ? last_ns_ : start_ns_);
    const std::int64_t periods = since > 0 ? since / period_ns_ : 0;
    const std::int64_t base = have_last_ ? static_cast<std::int64_t>(last_step_) : 0;
    const std::int64_t max = base + periods + kStepSlackPeriods;
    return max > static_cast<std::int64_t>(UINT32_MAX) ? UINT32_MAX : static_cast<std::uint32_t>(max);
  }
  [[nodiscard]] std::optional<std::uint32_t> LastStep() const {
    return have_last_ ? std::optional<std::uint32_t>(last_step_) : std::nullopt;
  }

 private:
  [[nodiscard]] FrameVerdict Judge(std::uint32_t step, TimeNs now_ns, bool end) const {
    const std::int64_t next = have_last_ ? static_cast<std::int64_t>(last_step_) + 1 : 0;
    const auto s = static_cast<std::int64_t>(step);
    switch (schedule_) {
      case FrameSchedule::kReplay:
        return s >= next ? FrameVerdict::kNew : FrameVerdict::kOld;
      case FrameSchedule::kLockstep:
        if (have_last_ && s == next - 1 && !end) return FrameVerdict::kRepeat;
        if (s < next) return FrameVerdict::kOld;
        // The end follows the last frame answered, or the one after it (a frame whose answer the
        // simulator never got before it gave up).
        return (s == next || (end && s == next + 1)) ? FrameVerdict::kNew : FrameVerdict::kFuture;
      case FrameSchedule::kRealtime:
        if (s < next) return FrameVerdict::kOld;
        return step <= MaxPlausibleStep(now_ns) ? FrameVerdict::kNew : FrameVerdict::kFuture;
    }
    return FrameVerdict::kOld;
  }

  FrameSchedule schedule_;
  TimeNs period_ns_;
  TimeNs start_ns_;
  bool have_last_ = false;
  std::uint32_t last_step_ = 0;
  TimeNs last_ns_ = 0;
};

}  // namespace fsvf::link
