#pragma once
// Fixed-bin latency histogram (1 µs bins up to a limit, then one overflow bin). Written by one
// thread with relaxed atomics so another thread may read it while the run goes on. No allocation
// after construction.
#include <atomic>
#include <cstdint>
#include <memory>

#include "common/time/time.hpp"

namespace fsvf::exec {

class Histogram {
 public:
  explicit Histogram(TimeNs bin_ns = kNsPerUs, int bins = 20000)
      : bin_ns_(bin_ns), bins_(bins), counts_(std::make_unique<std::atomic<std::uint64_t>[]>(
                                          static_cast<std::size_t>(bins) + 1)) {}

  void Add(TimeNs x_ns) {
    const TimeNs b = x_ns < 0 ? 0 : x_ns / bin_ns_;
    const std::size_t i = b >= bins_ ? static_cast<std::size_t>(bins_) : static_cast<std::size_t>(b);
    counts_[i].fetch_add(1, std::memory_order_relaxed);
    count_.fetch_add(1, std::memory_order_relaxed);
    TimeNs m = max_ns_.load(std::memory_order_relaxed);
    while (x_ns > m && !max_ns_.compare_exchange_weak(m, x_ns, std::memory_order_relaxed)) {
    }
  }

  [[nodiscard]] std::uint64_t Count() const { return count_.load(std::memory_order_relaxed); }
  [[nodiscard]] TimeNs Max() const { return max_ns_.load(std::memory_order_relaxed); }
  /// Upper edge of the bin holding quantile p in [0, 1]; the overflow bin reports Max().
  [[nodiscard]] TimeNs Quantile(double p) const {
    const std::uint64_t n = Count();
    if (n == 0) return 0;
    const auto target = static_cast<std::uint64_t>(p * static_cast<double>(n - 1)) + 1;
    std::uint64_t acc = 0;
    for (int i = 0; i <= bins_; ++i) {
      acc += counts_[static_cast<std::size_t>(i)].load(std::memory_order_relaxed);
      if (acc >= target) return i == bins_ ? Max() : (i + 1) * bin_ns_;
    }
    return Max();
  }
  [[nodiscard]] int Bins() const { return bins_; }
  [[nodiscard]] TimeNs BinNs() const { return bin_ns_; }
  /// Samples in bin i (i == Bins() is the overflow bin).
  [[nodiscard]] std::uint64_t BinCount(int i) const {
    return counts_[static_cast<std::size_t>(i)].load(std::memory_order_relaxed);
  }
  /// Samples at or above the overflow edge.
  [[nodiscard]] std::uint64_t Overflow() const {
    return counts_[static_cast<std::size_t>(bins_)].load(std::memory_order_relaxed);
  }

 private:
  TimeNs bin_ns_;
  int bins_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> counts_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<TimeNs> max_ns_{0};
};

}  // namespace fsvf::exec
