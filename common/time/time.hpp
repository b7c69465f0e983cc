#pragma once
// Time is a signed 64-bit count of nanoseconds everywhere (sim time, mission time, frame stamps).
// Doubles in seconds appear only inside numerical cores (integrators, NLP).
#include <cmath>
#include <cstdint>

namespace fsvf {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;
inline constexpr TimeNs kNsPerMs = 1'000'000;
inline constexpr TimeNs kNsPerUs = 1'000;

/// Seconds to ns, rounded to the nearest ns (so 0.01 s is exactly 10'000'000 ns).
[[nodiscard]] inline TimeNs SecondsToNs(double t_s) {
  return static_cast<TimeNs>(std::llround(t_s * 1e9));
}
[[nodiscard]] constexpr double NsToSeconds(TimeNs t_ns) {
  return static_cast<double>(t_ns) * 1e-9;
}
/// Period of a rate [Hz]; exact for rates that divide 1e9.
[[nodiscard]] inline TimeNs PeriodNs(double rate_hz) { return SecondsToNs(1.0 / rate_hz); }

}  // namespace fsvf
