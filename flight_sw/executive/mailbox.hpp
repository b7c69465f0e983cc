#pragma once
// Single-slot, timestamped, "latest wins" mailbox between exactly one writer thread and one reader
// thread. Triple buffer: the writer fills its private slot and publishes it with one atomic exchange;
// the reader takes the newest published slot with one atomic exchange. Neither side ever waits or
// locks, so the G&C task can read results and post requests without blocking. A value written while
// the previous one was not yet read replaces it (counted in Overwritten()).
#include <array>
#include <atomic>
#include <cstdint>
#include <utility>

#include "common/time/time.hpp"

namespace fsvf::exec {

template <typename T>
class Mailbox {
 public:
  Mailbox() = default;
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;

  /// Writer side: publish a value stamped t_ns (moved in; never blocks).
  void Write(T&& value, TimeNs t_ns) {
    Slot& s = slots_[back_];
    s.value = std::move(value);
    s.t_ns = t_ns;
    s.seq = ++write_seq_;
    const std::uint32_t prev = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    if (prev & kFresh) overwritten_.fetch_add(1, std::memory_order_relaxed);
    back_ = prev & kIndexMask;
  }
  void Write(const T& value, TimeNs t_ns) {
    T copy = value;
    Write(std::move(copy), t_ns);
  }

  /// Reader side: if a value was published since the last read, move it to `out` (and its stamp to
  /// `t_ns`) and return true. Never blocks.
  bool Read(T& out, TimeNs* t_ns = nullptr) {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint32_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndexMask;
    Slot& s = slots_[front_];
    out = std::move(s.value);
    if (t_ns) *t_ns = s.t_ns;
    last_read_seq_ = s.seq;
    return true;
  }

  /// True if a value is waiting (may be stale by the time Read() runs; Read() is authoritative).
  [[nodiscard]] bool HasNew() const { return (middle_.load(std::memory_order_acquire) & kFresh) != 0; }
  /// Values replaced before the reader took them.
  [[nodiscard]] std::uint64_t Overwritten() const {
    return overwritten_.load(std::memory_order_relaxed);
  }
  /// Sequence number (1, 2, ...) of the value last read (reader side only).
  [[nodiscard]] std::uint64_t LastReadSeq() const { return last_read_seq_; }

 private:
  static constexpr std::uint32_t kFresh = 4;
  static constexpr std::uint32_t kIndexMask = 3;
  struct Slot {
    T value{};
    TimeNs t_ns = 0;
    std::uint64_t seq = 0;
  };
  std::array<Slot, 3> slots_{};
  std::atomic<std::uint32_t> middle_{1};  // index of the published slot | kFresh
  std::uint32_t back_ = 0;                // writer's private slot
  std::uint32_t front_ = 2;               // reader's private slot
  std::uint64_t write_seq_ = 0;           // writer only
  std::uint64_t last_read_seq_ = 0;       // reader only
  std::atomic<std::uint64_t> overwritten_{0};
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
};

}  // namespace fsvf::exec
