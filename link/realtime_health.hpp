#pragma once
// Real-time health of an SVF run (pure: steps and times are inputs). Decides which commands the
// simulator applies and when a real-time run is invalid because of the facility (not the flight).
//
// Command age: a command answers SensorFrame `step`; applied at release k its age is k - step
// [periods]. Nominal age is 1 (the frame of step k-1 is answered before release k).
//   age <= kLateAgePeriods (1)                         on time, applied
//   kLateAgePeriods < age <= stale_age_periods (3)     late: applied, counted
//   age > stale_age_periods                            stale: never applied, counted
// Without a fresh command the last applied one is held (thrust and vane angles kept, engine request
// repeated); the age of the command in effect keeps growing, and once it exceeds
// max_command_age_periods (10) the run is invalid. The limit applies from the first command on (the
// vehicle rests on the pad with the engine off until then).
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "common/time/time.hpp"

namespace fsvf::link {

/// The validity limits of a real-time run (docs/svf.md says why each number).
struct ValidityLimits {
  std::uint32_t stale_age_periods = 3;        ///< older commands are never applied
  std::uint32_t max_command_age_periods = 10; ///< command in effect older than this: run invalid
  TimeNs max_stall_ns = 500 * kNsPerMs;       ///< own loop woke later than this: run invalid
  double max_frame_loss_fraction = 0.05;      ///< valid frames lost (sequence) / expected: invalid above
  std::uint64_t min_frames_for_loss = 100;    ///< the fraction is judged from this many frames on
};

inline constexpr std::uint32_t kLateAgePeriods = 1;

enum class CommandDecision : std::uint8_t { kApply, kApplyLate, kStale, kNone };

struct CommandAgeStats {
  std::uint64_t applied = 0;   ///< fresh commands applied (late ones included)
  std::uint64_t late = 0;
  std::uint64_t stale = 0;     ///< received but not applied
  std::uint64_t held = 0;      ///< periods that ran on a held command (no fresh one)
  std::uint32_t max_age_periods = 0;  ///< of the command in effect, over the run
  std::optional<std::uint32_t> Quantile(double q) const;  ///< of the applied commands' ages
  std::array<std::uint64_t, 64> age_counts{};  ///< applied commands by age; last bin: >= 63
};

class CommandAgeTracker {
 public:
  explicit CommandAgeTracker(const ValidityLimits& limits) : limits_(limits) {}

  /// Release k: `fresh` is the newest command received since the previous release (if any).
  /// Returns whether to apply it; updates the age of the command in effect.
  CommandDecision OnRelease(std::uint32_t k, const std::optional<std::uint32_t>& fresh_step) {
    CommandDecision d = CommandDecision::kNone;
    if (fresh_step) {
      const std::int64_t age = static_cast<std::int64_t>(k) - static_cast<std::int64_t>(*fresh_step);
      if (age > static_cast<std::int64_t>(limits_.stale_age_periods) || age < 0) {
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
    if (d != CommandDecision::kApply && d != CommandDecision::kApplyLate && applied_step_) ++stats_.held;
    if (applied_step_) {
      age_ = k - *applied_step_;
      stats_.max_age_periods = std::max(stats_.max_age_periods, age_);
    }
    return d;
  }
  /// The command in effect is older than the limit (only once a command was applied).
  [[nodiscard]] bool Exceeded() const { return applied_step_.has_value() && age_ > limits_.max_command_age_periods; }
  [[nodiscard]] std::uint32_t AgePeriods() const { return age_; }
  [[nodiscard]] const CommandAgeStats& Stats() const { return stats_; }

 private:
  ValidityLimits limits_;
  std::optional<std::uint32_t> applied_step_;
  std::uint32_t age_ = 0;
  CommandAgeStats stats_;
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

}  // namespace fsvf::link
