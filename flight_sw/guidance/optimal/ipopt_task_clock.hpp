#pragma once
// Ipopt 3.11 times each of its internal tasks with getrusage (Ipopt::CpuTime and Ipopt::SysTime: two
// system calls per task start and end, measured at ~25 % of a guidance solve on these virtual
// machines; 3.14 made the timing optional, 3.11 cannot turn it off). ipopt_task_clock.cpp defines both
// functions in our binaries, where they take precedence over libipopt's (its calls go through the PLT)
// and read the vDSO monotonic clock instead: Ipopt's task timings and "CPU secs" become wall time and
// its system time reads 0. Nothing here uses Ipopt's timings or max_cpu_time (the deadline is ours).
namespace fsvf::guidance {

/// True: referencing this pulls ipopt_task_clock.o into every binary that links the guidance.
bool IpoptTaskClockIsMonotonic();

}  // namespace fsvf::guidance
