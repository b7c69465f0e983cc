#include "flight_sw/executive/executive.hpp"

#include <catch2/catch.hpp>

#include <pthread.h>
#include <sys/mman.h>

#include <array>
#include <vector>
#include <atomic>
#include <chrono>
#include <thread>

#include "flight_sw/test_support/alloc_counter.hpp"

using namespace fsvf;
using fsvf::test::CountAllocationsOnThisThread;
using fsvf::test::CountedAllocations;

namespace {

constexpr TimeNs kPeriod = 10 * kNsPerMs;

// Frame k at t = k * period; counts allocations of the G&C thread from its first poll on.
class FakeFrames : public exec::FrameSource {
 public:
  bool Poll(msg::SensorFrame& out) override {
    if (!counting_) {
      CountAllocationsOnThisThread(true);
      counting_ = true;
      start_allocs_ = CountedAllocations();
    }
    out = msg::SensorFrame{};
    out.t_ns = static_cast<TimeNs>(k_) * kPeriod;
    out.step = k_++;
    return true;
  }
  std::uint64_t start_allocs_ = 0;

 private:
  bool counting_ = false;
  std::uint32_t k_ = 0;
};

class FakeSink : public exec::CommandSink {
 public:
  void Send(const msg::ActuatorCommand& cmd) override {
    if (n_ < cmds_.size()) cmds_[n_] = cmd;
    ++n_;
  }
  std::array<msg::ActuatorCommand, 1000> cmds_{};
  std::size_t n_ = 0;
};

// Asks for a plan every 10 steps; a result carries the step it was asked at in its plan.
class FakeCore : public exec::GncCore {
 public:
  msg::ActuatorCommand Step(const msg::SensorFrame& f) override {
    msg::ActuatorCommand c;
    c.t_ns = f.t_ns;
    c.step = f.step;
    c.thrust_cmd_N = 100.0 + f.step;
    row_.t_ns = f.t_ns;
    row_.step = f.step;
    if (f.step % 10 == 0) {
      guidance::PlanRequest r;
      r.id = ++next_id_;
      r.t_request_ns = f.t_ns;
      r.t_apply_ns = f.t_ns + 5 * kPeriod;
      r.problem.mass_kg = 60.0;
      pending_ = r;
    }
    return c;
  }
  std::optional<guidance::PlanRequest> TakePlanRequest() override {
    std::optional<guidance::PlanRequest> r;
    r.swap(pending_);
    return r;
  }
  void OfferPlanResult(guidance::PlanResult&& r) override {
    ++results_;
    last_id_ = r.id;
    if (r.result.trajectory.points.size() != 2 || r.t_apply_ns <= 0) bad_results_++;
  }
  [[nodiscard]] const fsw::FlightLogRow& LastLog() const override { return row_; }

  int results_ = 0;
  int bad_results_ = 0;
  std::uint32_t last_id_ = 0;

 private:
  fsw::FlightLogRow row_;
  std::optional<guidance::PlanRequest> pending_;
  std::uint32_t next_id_ = 0;
};

// Takes 3 ms and allocates freely (it is not the G&C thread).
class FakeSolver : public exec::PlanSolver {
 public:
  guidance::PlanResult Solve(const guidance::PlanRequest& req) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
    guidance::PlanResult r;
    r.id = req.id;
    r.t_apply_ns = req.t_apply_ns;
    r.result.status = guidance::SolveStatus::kSuccess;
    r.result.trajectory.points.resize(2);
    r.result.message = "a message long enough to need the heap, surely more than sso";
    ++solves_;
    return r;
  }
  std::atomic<int> solves_{0};
};

class CountingLog : public exec::LogSink {
 public:
  void Write(std::uint64_t seq, const fsw::FlightLogRow& row) override {
    if (rows_ > 0 && (seq != last_seq_ + 1 || row.step != last_step_ + 1)) order_ok_ = false;
    last_seq_ = seq;
    last_step_ = row.step;
    ++rows_;
  }
  std::uint64_t rows_ = 0;
  bool order_ok_ = true;

 private:
  std::uint64_t last_seq_ = 0;
  std::uint32_t last_step_ = 0;
};

// Plain commands, no plan requests (no heap on the G&C thread); at step 3 it writes once into each
// page of `touch` (memory mapped but never touched) and uses `stack_bytes` of fresh stack.
class TouchingCore : public exec::GncCore {
 public:
  TouchingCore(unsigned char* touch, std::size_t touch_bytes, std::size_t stack_bytes,
               std::size_t heap_bytes = 0)
      : touch_(touch), touch_bytes_(touch_bytes), stack_bytes_(stack_bytes), heap_bytes_(heap_bytes) {}
  msg::ActuatorCommand Step(const msg::SensorFrame& f) override {
    if (f.step == 3) {
      for (std::size_t i = 0; i < touch_bytes_; i += 4096) touch_[i] = 1;
      sum_ += DeepStack(stack_bytes_);
      if (heap_bytes_ > 0) heap_.assign(heap_bytes_, 1);  // this thread's first allocation
    }
    msg::ActuatorCommand c;
    c.t_ns = f.t_ns;
    c.step = f.step;
    return c;
  }
  std::optional<guidance::PlanRequest> TakePlanRequest() override { return std::nullopt; }
  void OfferPlanResult(guidance::PlanResult&&) override {}
  [[nodiscard]] const fsw::FlightLogRow& LastLog() const override { return row_; }
  unsigned sum_ = 0;

 private:
  [[gnu::noinline]] static unsigned DeepStack(std::size_t bytes) {
    if (bytes == 0) return 0;
    volatile unsigned char buf[8192];
    for (std::size_t i = 0; i < sizeof buf; i += 4096) buf[i] = 2;
    const unsigned deeper = DeepStack(bytes > sizeof buf ? bytes - sizeof buf : 0);
    return deeper + buf[0];
  }
  unsigned char* touch_;
  std::size_t touch_bytes_;
  std::size_t stack_bytes_;
  std::size_t heap_bytes_;
  std::vector<unsigned char> heap_;
  fsw::FlightLogRow row_;
};

struct Mapping {
  explicit Mapping(std::size_t n) : bytes(n) {
    void* p = mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    REQUIRE(p != MAP_FAILED);
    data = static_cast<unsigned char*>(p);
  }
  ~Mapping() { munmap(data, bytes); }
  std::size_t bytes;
  unsigned char* data = nullptr;
};

// New threads get a default stack larger than any glibc holds in its cache of joined threads'
// stacks (those keep pages an earlier test faulted in), so the G&C thread starts on fresh pages.
class FreshThreadStacks {
 public:
  FreshThreadStacks() {
    static std::size_t bump = 0;
    REQUIRE(pthread_getattr_default_np(&saved_) == 0);
    pthread_attr_t a;
    REQUIRE(pthread_attr_init(&a) == 0);
    bump += std::size_t{1024} * 1024;
    REQUIRE(pthread_attr_setstacksize(&a, std::size_t{64} * 1024 * 1024 + bump) == 0);
    REQUIRE(pthread_setattr_default_np(&a) == 0);
    pthread_attr_destroy(&a);
  }
  ~FreshThreadStacks() {
    pthread_setattr_default_np(&saved_);
    pthread_attr_destroy(&saved_);
  }

 private:
  pthread_attr_t saved_{};
};

// Under ThreadSanitizer or AddressSanitizer the runtime's shadow memory faults pages of its own in
// any thread (2 in CI's TSan run), so "no page fault" is a claim about the plain build only.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

exec::ExecutiveStats RunTouching(TouchingCore& core, bool lock_memory, std::size_t prefault_bytes,
                                 bool* locked = nullptr, std::size_t prefault_heap_bytes = 0) {
  const FreshThreadStacks fresh;
  FakeFrames frames;
  FakeSink sink;
  FakeSolver solver;
  CountingLog log;
  exec::ExecutiveParams p;
  p.period_ns = kPeriod;
  p.max_cycles = 8;
  p.realtime = false;
  p.lock_memory = lock_memory;
  p.prefault_stack_bytes = prefault_bytes;
  p.prefault_heap_bytes = prefault_heap_bytes;
  exec::Executive ex(core, frames, sink, solver, log, p);
  ex.Start();
  if (locked != nullptr) *locked = ex.MemoryLocked();
  ex.WaitForCycles();
  ex.Stop();
  return ex.Stats();
}

}  // namespace

TEST_CASE("Executive: page faults of the G&C thread are counted; locked memory takes none",
          "[executive][realtime]") {
  constexpr std::size_t kPages = 64;
  SECTION("memory not locked: one fault per page touched for the first time") {
    Mapping m(kPages * 4096);
    TouchingCore core(m.data, m.bytes, 0);
    const exec::ExecutiveStats s = RunTouching(core, false, 0);
    CHECK(s.steps == 8);
    CHECK(s.gnc_page_faults >= kPages);
    CHECK(s.gnc_cycles_with_faults >= 1);
    REQUIRE(s.gnc_first_fault_cycle.has_value());
    if (kSanitized) {
      WARN("sanitizer build: exact page-fault counts not checked");
      return;
    }
    CHECK(s.gnc_page_faults < kPages + 32);
    CHECK(*s.gnc_first_fault_cycle == 3);  // the step that touched the pages (frame k in cycle k)
  }
  SECTION("memory locked (MCL_CURRENT populates the mapping): no fault in the loop") {
    Mapping m(kPages * 4096);
    TouchingCore core(m.data, m.bytes, 0);
    bool locked = false;
    const exec::ExecutiveStats s = RunTouching(core, true, 0, &locked);
    if (!locked) {
      WARN("mlockall not permitted here: the locked case is not checked");
      return;
    }
    CHECK(s.steps == 8);
    if (kSanitized) {
      WARN("sanitizer build: page faults not checked");
      return;
    }
    CHECK(s.gnc_page_faults == 0);
    CHECK(s.gnc_cycles_with_faults == 0);
    CHECK_FALSE(s.gnc_first_fault_cycle.has_value());
  }
}

TEST_CASE("Executive: the G&C thread's first allocation takes no page fault once its heap is prefaulted",
          "[executive][realtime]") {
  // Declared before any test whose G&C thread allocates: glibc hands a joined thread's arena to the
  // next thread, so run alone or first this is the thread's first arena (without the prefault: 32
  // faults, checked with PrefaultHeap disabled). No unprefaulted reference: arenas are reused.
  constexpr std::size_t kHeap = std::size_t{256} * 1024;  // a first allocation in the loop (the first transition's)
  {
    TouchingCore core(nullptr, 0, 0, kHeap);
    bool locked = false;
    const exec::ExecutiveStats s = RunTouching(core, true, 0, &locked, std::size_t{1024} * 1024);
    if (!locked) {
      WARN("mlockall not permitted here: not checked");
      return;
    }
    CHECK(s.steps == 8);
    if (kSanitized) {
      WARN("sanitizer build: page faults not checked");
    } else {
      CHECK(s.gnc_page_faults == 0);
    }
  }
}

TEST_CASE("Executive: the G&C stack is prefaulted before the first release, even unlocked",
          "[executive][realtime]") {
  constexpr std::size_t kDeep = std::size_t{160} * 1024;  // 40 pages deeper than any earlier cycle went
  SECTION("prefaulted 256 kB: the deep step takes no fault") {
    TouchingCore core(nullptr, 0, kDeep);
    const exec::ExecutiveStats s = RunTouching(core, false, std::size_t{256} * 1024);
    CHECK(s.steps == 8);
    if (kSanitized) {
      WARN("sanitizer build: page faults not checked");
    } else {
      CHECK(s.gnc_page_faults == 0);
    }
  }
  SECTION("reference: not prefaulted, the same step faults its stack pages in") {
    TouchingCore core(nullptr, 0, kDeep);
    const exec::ExecutiveStats s = RunTouching(core, false, 0);
    CHECK(s.steps == 8);
    CHECK(s.gnc_page_faults >= 30);
  }
}

TEST_CASE("Executive: a short real-time run steps every period, solves asynchronously, logs every "
          "row, and the G&C thread never allocates",
          "[executive][realtime]") {
  FakeCore core;
  FakeFrames frames;
  FakeSink sink;
  FakeSolver solver;
  CountingLog log;
  exec::ExecutiveParams p;
  p.period_ns = kPeriod;
  p.max_cycles = 100;  // 1 s
  p.log_capacity = 256;
  exec::Executive ex(core, frames, sink, solver, log, p);

  const auto t0 = std::chrono::steady_clock::now();
  ex.Start();
  ex.WaitForCycles();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // let the last solve finish
  ex.Stop();
  const exec::ExecutiveStats s = ex.Stats();

  for (const std::string& n : ex.Notes()) WARN(n);
  INFO("wake-up latency p50/p99/max [us]: " << ex.WakeupLatency().Quantile(0.5) / 1000 << " / "
                                            << ex.WakeupLatency().Quantile(0.99) / 1000 << " / "
                                            << ex.WakeupLatency().Max() / 1000);
  CHECK(s.cycles == 100);
  CHECK(s.steps + s.frames_missing == s.cycles);
  CHECK(sink.n_ == s.steps);
  for (std::size_t i = 0; i < sink.n_ && i < sink.cmds_.size(); ++i) {
    CHECK(sink.cmds_[i].step == i);
  }
  // Absolute release times: 100 periods take 1 s (+ slack for a loaded CI machine), never less.
  CHECK(wall_s >= 0.99);
  CHECK(wall_s < 3.0);
  CHECK(ex.WakeupLatency().Count() == 100);
  CHECK(ex.ExecutionTime().Count() == 100);
  // Requests every 10 steps; the 3 ms solver answers each before the next one.
  CHECK(s.requests_posted == 10);
  CHECK(s.solves == 10);
  CHECK(core.results_ >= 9);
  CHECK(core.bad_results_ == 0);
  // Logger: every row arrives in order, with no gap, or the drops are counted.
  CHECK(log.rows_ + s.log_rows_dropped == s.steps);
  CHECK(s.log_rows_written == log.rows_);
  CHECK(log.order_ok_);
  CHECK(s.log_gaps == s.log_rows_dropped);
  // The G&C thread did not allocate after its first cycle started.
  CHECK(CountedAllocations() - frames.start_allocs_ == 0);
}

TEST_CASE("Executive: a step longer than the period is counted as an overrun and slips",
          "[executive][realtime]") {
  struct SlowCore : FakeCore {
    msg::ActuatorCommand Step(const msg::SensorFrame& f) override {
      if (f.step == 5) std::this_thread::sleep_for(std::chrono::milliseconds(35));
      return FakeCore::Step(f);
    }
  } core;
  FakeFrames frames;
  FakeSink sink;
  FakeSolver solver;
  CountingLog log;
  exec::ExecutiveParams p;
  p.period_ns = kPeriod;
  p.max_cycles = 20;
  exec::Executive ex(core, frames, sink, solver, log, p);
  ex.Start();
  ex.WaitForCycles();
  ex.Stop();
  const exec::ExecutiveStats s = ex.Stats();
  CHECK(s.overruns >= 1);
  CHECK(s.slips >= 2);  // 35 ms in a 10 ms period: at least 2 whole release times skipped
  CHECK(s.slips <= 10);
  CHECK(ex.ExecutionTime().Max() >= 35 * kNsPerMs);
}

TEST_CASE("Executive: a logger that cannot keep up loses rows visibly, never blocking G&C",
          "[executive][realtime]") {
  static constexpr int kWriteMs = 50;  // five periods per row
  struct SlowLog : CountingLog {
    void Write(std::uint64_t seq, const fsw::FlightLogRow& row) override {
      std::this_thread::sleep_for(std::chrono::milliseconds(kWriteMs));
      CountingLog::Write(seq, row);
      seqs_.push_back(seq);
    }
    std::vector<std::uint64_t> seqs_;
  } log;
  FakeCore core;
  FakeFrames frames;
  FakeSink sink;
  FakeSolver solver;
  exec::ExecutiveParams p;
  p.period_ns = kPeriod;
  p.max_cycles = 50;
  p.log_capacity = 4;
  p.logger_poll_ns = kNsPerMs;
  exec::Executive ex(core, frames, sink, solver, log, p);
  ex.Start();
  ex.WaitForCycles();
  ex.Stop();
  const exec::ExecutiveStats s = ex.Stats();
  CHECK(s.steps == 50);
  CHECK(s.log_rows_dropped > 0);
  CHECK(log.rows_ + s.log_rows_dropped == 50);
  CHECK(s.log_gaps == s.log_rows_dropped);
  // Never blocking: had one G&C step waited for a log write, it would have lasted >= kWriteMs. (Not
  // overruns == 0: on a loaded machine a step can overrun for reasons that are not the logger.)
  CHECK(ex.ExecutionTime().Max() < kWriteMs * kNsPerMs);
}

TEST_CASE("Executive: without real-time scheduling or memory locking it runs and says so",
          "[executive][realtime]") {
  FakeCore core;
  FakeFrames frames;
  FakeSink sink;
  FakeSolver solver;
  CountingLog log;
  exec::ExecutiveParams p;
  p.period_ns = kPeriod;
  p.max_cycles = 5;
  p.realtime = false;
  p.lock_memory = false;
  exec::Executive ex(core, frames, sink, solver, log, p);
  ex.Start();
  ex.WaitForCycles();
  ex.Stop();
  CHECK_FALSE(ex.RealtimeGranted());
  CHECK_FALSE(ex.MemoryLocked());
  REQUIRE(ex.Notes().size() == 1);
  CHECK_THAT(ex.Notes()[0], Catch::Contains("SCHED_OTHER"));
  CHECK(ex.Stats().steps == 5);
  ex.Stop();  // idempotent
}
