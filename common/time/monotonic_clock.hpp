#pragma once
// The one adapter to the host's monotonic clock (CLOCK_MONOTONIC, read through the vDSO: no system
// call). Used for real-time pacing, link timeouts and wall-clock measurements; never for sim time.
#include "common/time/time.hpp"

namespace fsvf {

/// Nanoseconds of CLOCK_MONOTONIC.
[[nodiscard]] TimeNs MonotonicNowNs();
/// Sleeps until CLOCK_MONOTONIC reaches t_ns (absolute clock_nanosleep; again after a signal).
void SleepUntilMonotonicNs(TimeNs t_ns);

}  // namespace fsvf
