#include "flight_sw/executive/executive.hpp"

#include "common/time/monotonic_clock.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace fsvf::exec {
namespace {

/// Minor + major page faults of the calling thread so far (0 if getrusage fails: never here).
std::uint64_t ThreadPageFaults() {
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) != 0) return 0;
  return static_cast<std::uint64_t>(ru.ru_minflt) + static_cast<std::uint64_t>(ru.ru_majflt);
}

/// Touches `bytes` of this thread's stack below the caller's frame so the loop never faults them in.
[[gnu::noinline]] unsigned PrefaultStack(std::size_t bytes) {
  if (bytes == 0) return 0;
  constexpr std::size_t kChunk = std::size_t{16} * 1024;
  volatile unsigned char buf[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 4096) buf[i] = 0;
  const unsigned deeper = bytes > kChunk ? PrefaultStack(bytes - kChunk) : 0u;
  return deeper + buf[0];  // read after the recursion: the frame stays live (no tail call)
}

/// Creates this thread's malloc arena and grows it by `bytes`, touched, before the loop needs it.
void PrefaultHeap(std::size_t bytes) {
  if (bytes == 0) return;
  auto* p = static_cast<volatile unsigned char*>(std::malloc(bytes));
  if (p == nullptr) return;
  for (std::size_t i = 0; i < bytes; i += 4096) p[i] = 0;
  std::free(const_cast<unsigned char*>(p));
}

}  // namespace

Executive::Executive(GncCore& core, FrameSource& frames, CommandSink& commands, PlanSolver& solver,
                     LogSink& log, const ExecutiveParams& params)
    : core_(core),
      frames_(frames),
      commands_(commands),
      solver_(solver),
      log_(log),
      params_(params),
      ring_(params.log_capacity) {}

Executive::~Executive() { Stop(); }

void Executive::SetPriority(std::thread& t, int priority, const char* name) {
  if (!params_.realtime) return;
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(t.native_handle(), SCHED_FIFO, &sp);
  if (rc != 0) {
    rt_granted_ = false;
    notes_.push_back(std::string("SCHED_FIFO ") + std::to_string(priority) + " not permitted for the " +
                     name + " thread (" + std::strerror(rc) + "): running SCHED_OTHER");
  } else {
    notes_.push_back(std::string(name) + " thread: SCHED_FIFO " + std::to_string(priority));
  }
}

void Executive::Start() {
  if (started_) return;
  started_ = true;
  if (params_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      memory_locked_ = true;
      // Freed memory stays in the process (locked, resident): no munmap/trim from the solver's frees.
      const bool kept = mallopt(M_TRIM_THRESHOLD, -1) == 1 && mallopt(M_MMAP_MAX, 0) == 1;
      notes_.push_back(kept ? "mlockall: memory locked; malloc keeps freed memory (no trim, no mmap)"
                            : "mlockall: memory locked; mallopt refused: freed memory may be unmapped");
    } else {
      notes_.push_back(std::string("mlockall not permitted (") + std::strerror(errno) +
                       "): pages may fault in the G&C task");
    }
  }
  rt_granted_ = params_.realtime;
  if (!params_.realtime) notes_.push_back("realtime scheduling not requested: SCHED_OTHER");
  logger_ = std::thread([this] { LoggerLoop(); });
  SetPriority(logger_, params_.logger_priority, "logger");
  solver_thread_ = std::thread([this] { SolverLoop(); });
  SetPriority(solver_thread_, params_.solver_priority, "solver");
  gnc_ = std::thread([this] { GncLoop(); });
  SetPriority(gnc_, params_.gnc_priority, "G&C");
}

void Executive::WaitForCycles() {
  if (params_.max_cycles == 0) return;
  while (!gnc_done_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Executive::Stop() {
  if (!started_) return;
  started_ = false;
  stop_.store(true, std::memory_order_release);
  request_signal_.fetch_add(1, std::memory_order_release);
  request_signal_.notify_all();
  if (gnc_.joinable()) gnc_.join();
  if (solver_thread_.joinable()) solver_thread_.join();
  if (logger_.joinable()) logger_.join();
  DrainLog();
  // Rows dropped after the last one the logger saw leave no gap behind them: count them here.
  const std::uint64_t offered = ring_.Offered();
  const std::uint64_t seen = seen_any_ ? last_seq_ + 1 : 0;
  if (offered > seen) log_gaps_.fetch_add(offered - seen, std::memory_order_relaxed);
  seen_any_ = offered > 0;
  last_seq_ = offered > 0 ? offered - 1 : 0;
  if (memory_locked_) {
    munlockall();
    memory_locked_ = false;
  }
}

void Executive::GncLoop() {
  const TimeNs period = params_.period_ns;
  (void)PrefaultStack(params_.prefault_stack_bytes);
  PrefaultHeap(params_.prefault_heap_bytes);
  TimeNs release = MonotonicNowNs() + period;
  msg::SensorFrame frame;
  guidance::PlanResult result;
  std::uint64_t cycles = 0;
  std::uint64_t faults_before = ThreadPageFaults();
  while (!stop_.load(std::memory_order_acquire) &&
         (params_.max_cycles == 0 || cycles < params_.max_cycles)) {
    SleepUntilMonotonicNs(release);
    const TimeNs woke = MonotonicNowNs();
    wakeup_latency_.Add(woke - release);

    if (results_.Read(result)) {
      core_.OfferPlanResult(std::move(result));
      results_offered_.fetch_add(1, std::memory_order_relaxed);
    }
    if (frames_.Poll(frame)) {
      const msg::ActuatorCommand cmd = core_.Step(frame);
      commands_.Send(cmd);
      ring_.Push(core_.LastLog());
      if (auto req = core_.TakePlanRequest()) {
        requests_.Write(std::move(*req), frame.t_ns);
        requests_posted_.fetch_add(1, std::memory_order_relaxed);
        request_signal_.fetch_add(1, std::memory_order_release);
        request_signal_.notify_one();
      }
      steps_.fetch_add(1, std::memory_order_relaxed);
    } else {
      frames_missing_.fetch_add(1, std::memory_order_relaxed);
    }

    const TimeNs done = MonotonicNowNs();
    execution_time_.Add(done - woke);
    const std::uint64_t faults_now = ThreadPageFaults();
    if (cycles > 0 && faults_now > faults_before) {  // the first cycle touches its code and data
      gnc_page_faults_.fetch_add(faults_now - faults_before, std::memory_order_relaxed);
      if (gnc_cycles_with_faults_.load(std::memory_order_relaxed) == 0) {
        gnc_first_fault_cycle_.store(cycles, std::memory_order_relaxed);
      }
      gnc_cycles_with_faults_.fetch_add(1, std::memory_order_release);
    }
    faults_before = faults_now;
    ++cycles;
    cycles_.store(cycles, std::memory_order_relaxed);
    release += period;
    if (done > release) {
      overruns_.fetch_add(1, std::memory_order_relaxed);
      // Skip the release times already past instead of running a burst of late cycles.
      const TimeNs missed = (done - release) / period;
      if (missed > 0) {
        slips_.fetch_add(static_cast<std::uint64_t>(missed), std::memory_order_relaxed);
        // Attribution: a slip while a solve runs may be the solver's (same core, lower priority
        // only if SCHED_FIFO was granted); one with the solver idle is the platform's.
        if (solver_busy_.load(std::memory_order_relaxed)) {
          slips_during_solve_.fetch_add(static_cast<std::uint64_t>(missed), std::memory_order_relaxed);
        }
        release += missed * period;
      }
    }
  }
  gnc_done_.store(true, std::memory_order_release);
}

void Executive::SolverLoop() {
  guidance::PlanRequest req;
  std::uint32_t seen = request_signal_.load(std::memory_order_acquire);
  while (!stop_.load(std::memory_order_acquire)) {
    if (!requests_.Read(req)) {
      request_signal_.wait(seen, std::memory_order_acquire);
      seen = request_signal_.load(std::memory_order_acquire);
      continue;
    }
    const TimeNs t0 = MonotonicNowNs();
    solver_busy_.store(true, std::memory_order_relaxed);
    guidance::PlanResult res = solver_.Solve(req);
    solver_busy_.store(false, std::memory_order_relaxed);
    solve_time_.Add(MonotonicNowNs() - t0);
    solves_.fetch_add(1, std::memory_order_relaxed);
    res.id = req.id;
    res.t_apply_ns = req.t_apply_ns;
    results_.Write(std::move(res), req.t_apply_ns);
  }
}

void Executive::DrainLog() {
  SpscRing<fsw::FlightLogRow>::Record rec;
  while (ring_.Pop(rec)) {
    if (seen_any_ && rec.seq != last_seq_ + 1) {
      log_gaps_.fetch_add(rec.seq - last_seq_ - 1, std::memory_order_relaxed);
    } else if (!seen_any_ && rec.seq != 0) {
      log_gaps_.fetch_add(rec.seq, std::memory_order_relaxed);
    }
    seen_any_ = true;
    last_seq_ = rec.seq;
    log_.Write(rec.seq, rec.value);
    log_written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void Executive::LoggerLoop() {
  while (!stop_.load(std::memory_order_acquire)) {
    DrainLog();
    std::this_thread::sleep_for(std::chrono::nanoseconds(params_.logger_poll_ns));
  }
}

ExecutiveStats Executive::Stats() const {
  ExecutiveStats s;
  s.cycles = cycles_.load(std::memory_order_relaxed);
  s.steps = steps_.load(std::memory_order_relaxed);
  s.frames_missing = frames_missing_.load(std::memory_order_relaxed);
  s.overruns = overruns_.load(std::memory_order_relaxed);
  s.slips = slips_.load(std::memory_order_relaxed);
  s.slips_during_solve = slips_during_solve_.load(std::memory_order_relaxed);
  s.requests_posted = requests_posted_.load(std::memory_order_relaxed);
  s.requests_overwritten = requests_.Overwritten();
  s.results_offered = results_offered_.load(std::memory_order_relaxed);
  s.solves = solves_.load(std::memory_order_relaxed);
  s.log_rows_written = log_written_.load(std::memory_order_relaxed);
  s.log_rows_dropped = ring_.Dropped();
  s.log_gaps = log_gaps_.load(std::memory_order_relaxed);
  s.gnc_page_faults = gnc_page_faults_.load(std::memory_order_relaxed);
  s.gnc_cycles_with_faults = gnc_cycles_with_faults_.load(std::memory_order_acquire);
  if (s.gnc_cycles_with_faults > 0) s.gnc_first_fault_cycle = gnc_first_fault_cycle_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace fsvf::exec
