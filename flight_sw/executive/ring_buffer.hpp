#pragma once
// Preallocated single-producer / single-consumer ring buffer for the flight log. The G&C task pushes
// one record per period and never waits: when the logger has fallen behind the record is dropped and
// counted. Every pushed record carries a sequence number assigned before the drop decision, so the
// log reader sees gaps exactly where records were lost.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fsvf::exec {

template <typename T>
class SpscRing {
 public:
  struct Record {
    std::uint64_t seq = 0;
    T value{};
  };

  /// Capacity is rounded up to a power of two; all memory is allocated here.
  explicit SpscRing(std::size_t capacity) {
    std::size_t n = 2;
    while (n < capacity) n *= 2;
    buf_.resize(n);
    mask_ = n - 1;
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer: returns false (and counts a drop) when full. Never blocks, never allocates.
  bool Push(const T& value) {
    const std::uint64_t seq = next_seq_++;
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail > mask_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    Record& r = buf_[head & mask_];
    r.seq = seq;
    r.value = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: pops the oldest record; false when empty.
  bool Pop(Record& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    if (tail == head) return false;
    out = buf_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Records offered so far (= next sequence number); producer side, or after the producer stopped.
  [[nodiscard]] std::uint64_t Offered() const { return next_seq_; }
  [[nodiscard]] std::size_t Capacity() const { return mask_ + 1; }
  [[nodiscard]] std::uint64_t Dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<Record> buf_;
  std::size_t mask_ = 0;
  std::uint64_t next_seq_ = 0;  // producer only
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace fsvf::exec
