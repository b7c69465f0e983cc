#pragma once
// Real-time executive of the flight_sw process (adapters around the pure core):
//   - periodic G&C task: absolute clock_nanosleep on CLOCK_MONOTONIC, highest priority (SCHED_FIFO
//     when permitted); reads the newest sensor frame, runs one core step, sends the command, pushes the
//     log row into a preallocated ring, posts plan requests and picks up plan results through
//     single-slot latest-wins mailboxes. Never blocks, never allocates after start-up.
//   - solver worker (lower priority): one solve at a time (Ipopt/MUMPS is not thread-safe).
//     With memory locked, malloc keeps what it frees (no trim, no mmap'd chunks): a solver's
//     munmap would take mmap_lock for writing and send TLB-shootdown IPIs to the G&C's CPU.
//   - logger (lowest): drains the ring into a LogSink; sequence numbers make drops visible.
// Counters: overruns (execution longer than a period), slips (periods missed entirely), missing
// frames; histograms of wake-up latency, execution time and solve time.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/msg/messages.hpp"
#include "common/time/time.hpp"
#include "flight_sw/core/flight_log.hpp"
#include "flight_sw/guidance/planner/plan_types.hpp"
#include "flight_sw/executive/histogram.hpp"
#include "flight_sw/executive/mailbox.hpp"
#include "flight_sw/executive/ring_buffer.hpp"

namespace fsvf::exec {

/// Where sensor frames come from (the SVF link, a fake in tests). Called on the G&C thread: must not
/// block or allocate. Returns true with the newest frame received since the previous call.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual bool Poll(msg::SensorFrame& out) = 0;
};

/// Where actuator commands go. Called on the G&C thread: must not block or allocate.
class CommandSink {
 public:
  virtual ~CommandSink() = default;
  virtual void Send(const msg::ActuatorCommand& cmd) = 0;
};

/// Solves plan requests (runs on the solver thread; may allocate and take its time).
class PlanSolver {
 public:
  virtual ~PlanSolver() = default;
  virtual guidance::PlanResult Solve(const guidance::PlanRequest& request) = 0;
};

/// Receives log rows on the logger thread (file I/O belongs here).
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void Write(std::uint64_t seq, const fsw::FlightLogRow& row) = 0;
};

/// What the G&C task drives (fsw::FlightSoftware through FlightSoftwareCore, or a fake in tests).
class GncCore {
 public:
  virtual ~GncCore() = default;
  virtual msg::ActuatorCommand Step(const msg::SensorFrame& frame) = 0;
  virtual std::optional<guidance::PlanRequest> TakePlanRequest() = 0;
  virtual void OfferPlanResult(guidance::PlanResult&& result) = 0;
  [[nodiscard]] virtual const fsw::FlightLogRow& LastLog() const = 0;
};

struct ExecutiveParams {
  TimeNs period_ns = 10 * kNsPerMs;
  bool realtime = true;          ///< try SCHED_FIFO for the threads (noted when not permitted)
  bool lock_memory = true;       ///< try mlockall(MCL_CURRENT | MCL_FUTURE)
  int gnc_priority = 80;         ///< SCHED_FIFO priorities: G&C > solver > logger
  int solver_priority = 40;
  int logger_priority = 10;
  /// Stack the G&C thread touches before its first release: the pages a deep step needs are
  /// resident before the loop even when mlockall is refused (with MCL_FUTURE they already are).
  std::size_t prefault_stack_bytes = std::size_t{256} * 1024;
  /// Heap the G&C thread allocates, touches and frees before its first release: its first malloc
  /// creates the thread's arena (33 page faults even with mlockall, measured: the soak's cycle 100,
  /// the first mode transition) and the arena's growth faults too; freed with trim off, it stays.
  std::size_t prefault_heap_bytes = std::size_t{1024} * 1024;
  std::size_t log_capacity = 8192;   ///< ring records (about 80 s at 100 Hz)
  TimeNs logger_poll_ns = 20 * kNsPerMs;
  std::uint64_t max_cycles = 0;      ///< stop after this many periods (0: until Stop())
};

struct ExecutiveStats {
  std::uint64_t cycles = 0;
  std::uint64_t steps = 0;            ///< cycles that had a frame
  std::uint64_t frames_missing = 0;   ///< cycles without a new frame (no step)
  std::uint64_t overruns = 0;         ///< step finished after the next release time
  std::uint64_t slips = 0;            ///< release times skipped because the task woke too late
  std::uint64_t slips_during_solve = 0;  ///< of which while the solver thread was solving
  std::uint64_t requests_posted = 0;
  std::uint64_t requests_overwritten = 0;  ///< replaced in the mailbox before the solver took them
  std::uint64_t results_offered = 0;
  std::uint64_t solves = 0;
  std::uint64_t log_rows_written = 0;
  std::uint64_t log_rows_dropped = 0;      ///< ring full
  std::uint64_t log_gaps = 0;              ///< missing sequence numbers seen by the logger
  /// Page faults (minor + major, getrusage RUSAGE_THREAD) of the G&C thread after its first cycle,
  /// and the cycles that took any: a fault in the loop is memory not locked or not prefaulted.
  std::uint64_t gnc_page_faults = 0;
  std::uint64_t gnc_cycles_with_faults = 0;
  std::optional<std::uint64_t> gnc_first_fault_cycle;  ///< the first cycle that faulted (none: empty)
};

class Executive {
 public:
  Executive(GncCore& core, FrameSource& frames, CommandSink& commands, PlanSolver& solver,
            LogSink& log, const ExecutiveParams& params);
  ~Executive();
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;

  /// Starts the three threads (memory locking and priorities are attempted here; see Notes()).
  void Start();
  /// Blocks until max_cycles periods have run (returns at once if max_cycles == 0).
  void WaitForCycles();
  /// Stops and joins the threads; drains the log ring. Idempotent.
  void Stop();

  /// Snapshot of the counters (safe to call while running).
  [[nodiscard]] ExecutiveStats Stats() const;
  [[nodiscard]] const Histogram& WakeupLatency() const { return wakeup_latency_; }
  [[nodiscard]] const Histogram& ExecutionTime() const { return execution_time_; }
  [[nodiscard]] const Histogram& SolveTime() const { return solve_time_; }
  /// Start-up notes, e.g. "SCHED_FIFO not permitted for the G&C thread (EPERM): running SCHED_OTHER".
  [[nodiscard]] const std::vector<std::string>& Notes() const { return notes_; }
  [[nodiscard]] bool RealtimeGranted() const { return rt_granted_; }
  [[nodiscard]] bool MemoryLocked() const { return memory_locked_; }

 private:
  void GncLoop();
  void SolverLoop();
  void LoggerLoop();
  void DrainLog();
  void SetPriority(std::thread& t, int priority, const char* name);

  GncCore& core_;
  FrameSource& frames_;
  CommandSink& commands_;
  PlanSolver& solver_;
  LogSink& log_;
  ExecutiveParams params_;

  Mailbox<guidance::PlanRequest> requests_;
  Mailbox<guidance::PlanResult> results_;
  SpscRing<fsw::FlightLogRow> ring_;
  Histogram wakeup_latency_;
  Histogram execution_time_;
  Histogram solve_time_{kNsPerMs, 10000};

  std::atomic<bool> stop_{false};
  std::atomic<std::uint32_t> request_signal_{0};
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> steps_{0};
  std::atomic<std::uint64_t> frames_missing_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> slips_{0};
  std::atomic<std::uint64_t> slips_during_solve_{0};
  std::atomic<bool> solver_busy_{false};
  std::atomic<std::uint64_t> requests_posted_{0};
  std::atomic<std::uint64_t> results_offered_{0};
  std::atomic<std::uint64_t> solves_{0};
  std::atomic<std::uint64_t> log_written_{0};
  std::atomic<std::uint64_t> log_gaps_{0};
  std::atomic<std::uint64_t> gnc_page_faults_{0};
  std::atomic<std::uint64_t> gnc_cycles_with_faults_{0};
  std::atomic<std::uint64_t> gnc_first_fault_cycle_{0};  // valid once gnc_cycles_with_faults_ > 0
  std::atomic<bool> gnc_done_{false};
  std::uint64_t last_seq_ = 0;   // logger only
  bool seen_any_ = false;        // logger only

  std::thread gnc_;
  std::thread solver_thread_;
  std::thread logger_;
  std::vector<std::string> notes_;
  bool rt_granted_ = false;
  bool memory_locked_ = false;
  bool started_ = false;
};

}  // namespace fsvf::exec
