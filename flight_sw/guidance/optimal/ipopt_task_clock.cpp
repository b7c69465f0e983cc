#include "flight_sw/guidance/optimal/ipopt_task_clock.hpp"

#include <ctime>

#include <coin/IpUtils.hpp>

namespace Ipopt {

// Same signatures as coin/IpUtils.hpp; see ipopt_task_clock.hpp for why they are defined here.
Number CpuTime() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Number>(ts.tv_sec) + 1e-9 * static_cast<Number>(ts.tv_nsec);
}

Number SysTime() { return 0.0; }

}  // namespace Ipopt

namespace fsvf::guidance {

bool IpoptTaskClockIsMonotonic() { return Ipopt::SysTime() == 0.0; }

}  // namespace fsvf::guidance
