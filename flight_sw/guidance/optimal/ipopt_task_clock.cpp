#include "flight_sw/guidance/optimal/ipopt_task_clock.hpp"

#include <coin/IpUtils.hpp>

#include "common/time/monotonic_clock.hpp"

namespace Ipopt {

// Same signatures as coin/IpUtils.hpp; see ipopt_task_clock.hpp for why they are defined here.
Number CpuTime() { return fsvf::NsToSeconds(fsvf::MonotonicNowNs()); }

Number SysTime() { return 0.0; }

}  // namespace Ipopt

namespace fsvf::guidance {

bool IpoptTaskClockIsMonotonic() { return Ipopt::SysTime() == 0.0; }

}  // namespace fsvf::guidance
