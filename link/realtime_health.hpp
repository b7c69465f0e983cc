#pragma once
// Real-time health of an SVF run (pure: steps and times are inputs). Decides which commands the
// simulator applies and when a real-time run is invalid because of the facility (not the flight).
//
// Command age: a command answers SensorFrame `step`; applied at release k its age is k - step
// [periods]. A command computed within the period is applied at age 0 (the frame of step k was sent
// at the start of period k), one that crossed the release at age 1.
//   age <= kLateAgePeriods (1)                         on time, applied
//   kLateAgePeriods < age <= stale_age_periods (3)     late: applied, counted
//   age > stale_age_periods                            stale: never applied, counted
//   step <= the step of the command in effect          old (a replay, or overtaken on the way): never
//                                                      applied, counted; a command older than the one
//                                                      in effect must never replace it
// Without a fresh command the last applied one is held (thrust and vane angles kept, engine request
// repeated); the age of the command in effect keeps growing, and once it exceeds
// max_command_age_periods (10) the run is invalid. The limit applies from the first command on (the
// vehicle rests on the pad with the engine off until then).
//
// A hold of one period is release jitter (the command crossed the release instant); a period flown
// on a command older than kHeldAgePeriods (2) missed two fresh commands in a row. Such periods are
// bounded over the whole run (max_held_fraction) and over any kHeldWindowPeriods (max_held_in_window):
// a run whose commands were mostly held is not a test of the flight software, even if no single hold
// reached the command-age limit.
#include <algorithm>
#include <array>
#include <bitset>
#include <cstdint>
#include <optional>
#include <string>

#include "common/run/invalid_kind.hpp"
#include "common/time/time.hpp"

namespace fsvf::link {

/// The validity limits of a real-time run (docs/svf.md says why each number).
struct ValidityLimits {
  std::uint32_t stale_age_periods = 3;        ///< older commands are never applied
  std::uint32_t max_command_age_periods = 10; ///< command in effect older than this: run invalid
  TimeNs max_stall_ns = 500 * kNsPerMs;       ///< own loop woke later than this: run invalid
  double max_frame_loss_fraction = 0.05;      ///< valid frames lost (sequence) / expected: invalid above
  std::uint64_t min_frames_for_loss = 100;    ///< the fraction is judged from this many frames on
  double max_held_fraction = 0.05;            ///< periods on an old command / periods since the first
  double max_held_in_window = 0.5;            ///< ... within any kHeldWindowPeriods: invalid above
  std::uint64_t min_periods_for_held = 100;   ///< the whole-run fraction is judged from this many on
};

inline constexpr std::uint32_t kLateAgePeriods = 1;
inline constexpr std::uint32_t kHeldAgePeriods = 2;       ///< in effect older than this: held
inline constexpr std::uint32_t kHeldWindowPeriods = 100;  ///< the sliding window of the held bound

enum class CommandDecision : std::uint8_t { kApply, kApplyLate, kStale, kOld, kNone };

struct CommandAgeStats {
  std::uint64_t applied = 0;   ///< fresh commands applied (late ones included)
  std::uint64_t late = 0;
  std::uint64_t stale = 0;     ///< received too old: not applied
  std::uint64_t old = 0;       ///< not newer than the command in effect (replayed, reordered): not applied
  std::uint64_t held = 0;      ///< periods that ran on a held command (no fresh one)
  std::uint64_t periods = 0;   ///< periods since the first applied command (it included)
  std::uint64_t held_old = 0;  ///< periods flown on a command older than kHeldAgePeriods
  std::uint32_t held_old_max_in_window = 0;  ///< most such periods within any kHeldWindowPeriods
  std::uint32_t max_age_periods = 0;  ///< of the command in effect, over the run
  std::optional<std::uint32_t> Quantile(double q) const;  ///< of the applied commands' ages
  /// held_old / periods, or nullopt before the first command.
  [[nodiscard]] std::optional<double> HeldOldFraction() const {
    if (periods == 0) return std::nullopt;
    return static_cast<double>(held_old) / static_cast<double>(periods);
  }
  std::array<std::uint64_t, 64> age_counts{};  ///< applied commands by age; last bin: >= 63
};

class CommandAgeTracker {
 public:
  explicit CommandAgeTracker(const ValidityLimits& limits) : limits_(limits) {}

  /// Release k: `fresh_step` is the step of the newest command received since the previous release
  /// (if any). Returns whether to apply it; updates the age of the command in effect.
  CommandDecision OnRelease(std::uint32_t k, const std::optional<std::uint32_t>& fresh_step) {
    CommandDecision d = CommandDecision::kNone;
    if (fresh_step) {
      const std::int64_t age = static_cast<std::int64_t>(k) - static_cast<std::int64_t>(*fresh_step);
      if (applied_step_ && *fresh_step <= *applied_step_) {
        ++stats_.old;  // a replay or a command overtaken by a newer one: never goes back in time
        d = CommandDecision::kOld;
      } else if (age > static_cast<std::int64_t>(limits_.stale_age_periods) || age < 0) {
        ++stats_.stale;  // age < 0: a command for a frame not sent yet (a corrupted step): never applied
        d = CommandDecision::kStale;
      } else {
        const auto a = static_cast<std::uint32_t>(age);
        ++stats_.applied;
        ++stats_.age_counts[std::min<std::size_t>(a, stats_.age_counts.size() - 1)];
        if (a > kLateAgePeriods) ++stats_.late;
        applied_step_ = *fresh_step;
        d = a > kLateAgePeriods ? CommandDecision::kApplyLate : CommandDecision::kApply;
      }
    }
    const bool applied = d == CommandDecision::kApply || d == CommandDecision::kApplyLate;
    if (!applied && applied_step_) ++stats_.held;
    if (applied_step_) {
      age_ = k - *applied_step_;
      stats_.max_age_periods = std::max(stats_.max_age_periods, age_);
      ++stats_.periods;
      const bool held_old = age_ > kHeldAgePeriods;
      if (held_old) ++stats_.held_old;
      // Sliding window over the last kHeldWindowPeriods periods.
      const std::size_t slot = static_cast<std::size_t>(stats_.periods % kHeldWindowPeriods);
      if (window_.test(slot)) --in_window_;
      window_.set(slot, held_old);
      if (held_old) ++in_window_;
      stats_.held_old_max_in_window = std::max(stats_.held_old_max_in_window, in_window_);
    }
    return d;
  }
  /// The command in effect is older than the limit (only once a command was applied).
  [[nodiscard]] bool Exceeded() const { return applied_step_.has_value() && age_ > limits_.max_command_age_periods; }
  [[nodiscard]] std::uint32_t AgePeriods() const { return age_; }
  [[nodiscard]] const CommandAgeStats& Stats() const { return stats_; }
  [[nodiscard]] std::optional<std::uint32_t> AppliedStep() const { return applied_step_; }

 private:
  ValidityLimits limits_;
  std::optional<std::uint32_t> applied_step_;
  std::uint32_t age_ = 0;
  CommandAgeStats stats_;
  std::bitset<kHeldWindowPeriods> window_;
  std::uint32_t in_window_ = 0;
};

inline std::optional<std::uint32_t> CommandAgeStats::Quantile(double q) const {
  std::uint64_t total = 0;
  for (const auto c : age_counts) total += c;
  if (total == 0) return std::nullopt;
  // Nearest rank: the smallest age with at least ceil(q * total) samples at or below it.
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(q * static_cast<double>(total) + 0.999999999));
  std::uint64_t seen = 0;
  for (std::size_t a = 0; a < age_counts.size(); ++a) {
    seen += age_counts[a];
    if (seen >= rank) return static_cast<std::uint32_t>(a);
  }
  return static_cast<std::uint32_t>(age_counts.size() - 1);
}

/// Frames lost on the way as a fraction of the frames the peer sent (received + lost), or nullopt
/// below min_frames_for_loss.
[[nodiscard]] inline std::optional<double> FrameLossFraction(std::uint64_t received, std::uint64_t lost,
                                                             const ValidityLimits& limits) {
  const std::uint64_t sent = received + lost;
  if (sent < limits.min_frames_for_loss) return std::nullopt;
  return static_cast<double>(lost) / static_cast<double>(sent);
}

/// How the link ended for one process (what its last drain or poll reported).
enum class PeerEnd : std::uint8_t { kNone, kLost, kClosed, kError };

/// What one process saw of its own loop and of the link in a real-time run. The simulator fills the
/// command fields; flight_sw leaves them empty.
struct HealthObservation {
  const char* loop_name = "the loop";          ///< "the simulator loop", "the G&C task"
  const char* inbound_name = "frames";         ///< what the peer sends: "commands", "sensor frames"
  TimeNs max_wakeup_late_ns = 0;               ///< the own loop's worst wake-up, so far
  std::optional<std::uint32_t> max_late_step;  ///< the step of that wake-up, where known
  PeerEnd peer = PeerEnd::kNone;
  std::optional<TimeNs> since_fresh_command_ns;  ///< simulator: since the last command applied
  TimeNs peer_timeout_ns = 500 * kNsPerMs;
  const CommandAgeTracker* commands = nullptr;   ///< simulator: ages and holds
  std::uint32_t step = 0;                        ///< simulator: the current release
  std::uint64_t frames_received = 0;             ///< inbound, distinct sequence numbers
  std::uint64_t frames_lost = 0;                 ///< inbound, never arrived
  bool whole_run = false;  ///< the run is over: whole-run rules (frame loss, held fraction) apply too
};

struct Invalidity {
  run::InvalidKind kind = run::InvalidKind::kStalled;
  std::string reason;  ///< one sentence: the rule, the value and the limit
};

/// The validity rules of docs/svf.md in their order: the process's own stall first (it names
/// itself: the other side only saw the consequence), then the link's end, then the commands the
/// simulator applies (no command, age, holds in a window), then the whole-run rules at the end (the
/// fraction of periods held, frames lost). nullopt: valid so far.
[[nodiscard]] std::optional<Invalidity> JudgeRealtimeHealth(const HealthObservation& o, const ValidityLimits& limits);

}  // namespace fsvf::link
