#pragma once
// What the sequence numbers of the peer's valid frames say (pure: the endpoint feeds it each frame
// that passed the CRC, length and value checks, and nothing else).
//
// A 16-bit sequence number counts every frame one endpoint sends. The tracker keeps the newest
// number seen and which of the kWindow numbers behind it have arrived, so that:
//   - a forward step of d <= kWindow is the next frame (d - 1 missing: counted lost until they come);
//   - a number behind the newest, within the window, not seen yet, is a late frame (reordered on the
//     way): delivered, and no longer counted lost;
//   - a number already seen is a duplicate (a replay, a duplicated datagram): dropped;
//   - a jump beyond the window either way (a forged number, a frame of long ago) is implausible:
//     dropped and not counted, unless the next frame follows it (two in a row: the peer restarted,
//     the count starts again from there).
// Lost = expected (numbers from the base to the newest) - received (distinct numbers that arrived).
// In a valid run no gap approaches the window (the command-age limit ends a run after 10 periods
// without a command), so a jump beyond it is not what the peer sent.
#include <bitset>
#include <cstdint>

namespace fsvf::link {

enum class SequenceVerdict : std::uint8_t {
  kFirst,        ///< the base (the first frame, or the second of two after a jump)
  kNext,         ///< newer than every frame so far
  kLate,         ///< behind the newest, not seen before: deliver
  kDuplicate,    ///< seen before: drop
  kImplausible,  ///< beyond the window: drop
};

[[nodiscard]] constexpr bool Delivered(SequenceVerdict v) {
  return v == SequenceVerdict::kFirst || v == SequenceVerdict::kNext || v == SequenceVerdict::kLate;
}

struct SequenceCounters {
  std::uint64_t expected = 0;     ///< sequence numbers from each base to its newest
  std::uint64_t received = 0;     ///< distinct numbers among them that arrived
  std::uint64_t gaps = 0;         ///< forward steps by more than one
  std::uint64_t late = 0;         ///< frames that arrived behind a newer one (reordered)
  std::uint64_t duplicates = 0;   ///< dropped: a number seen before
  std::uint64_t implausible = 0;  ///< dropped: a jump beyond the window
  std::uint64_t resets = 0;       ///< the count started again (two frames in a row after a jump)
  [[nodiscard]] std::uint64_t Lost() const { return expected > received ? expected - received : 0; }
};

class SequenceTracker {
 public:
  static constexpr int kWindow = 128;

  SequenceVerdict OnFrame(std::uint16_t seq) {
    if (!have_) return Base(seq);
    const auto d = static_cast<std::int16_t>(static_cast<std::uint16_t>(seq - newest_));
    if (d > 0 && d <= kWindow) {
      if (d > 1) ++c_.gaps;
      seen_ <<= static_cast<std::size_t>(d);
      seen_.set(0);
      newest_ = seq;
      c_.expected += static_cast<std::uint64_t>(d);
      ++c_.received;
      probation_ = false;
      return SequenceVerdict::kNext;
    }
    if (d <= 0 && -d < kWindow) {
      const auto behind = static_cast<std::size_t>(-d);
      if (seen_.test(behind)) {
        ++c_.duplicates;
        return SequenceVerdict::kDuplicate;
      }
      seen_.set(behind);
      ++c_.received;
      ++c_.late;
      return SequenceVerdict::kLate;
    }
    if (probation_ && seq == probation_next_) {
      ++c_.resets;
      return Base(seq);
    }
    probation_ = true;
    probation_next_ = static_cast<std::uint16_t>(seq + 1U);
    ++c_.implausible;
    return SequenceVerdict::kImplausible;
  }

  /// Forget the numbers (a new handshake: the peer may have restarted); the counters stay.
  void Reset() {
    have_ = false;
    probation_ = false;
  }
  [[nodiscard]] const SequenceCounters& Counters() const { return c_; }

 private:
  SequenceVerdict Base(std::uint16_t seq) {
    have_ = true;
    probation_ = false;
    newest_ = seq;
    seen_.reset();
    seen_.set(0);
    ++c_.expected;
    ++c_.received;
    return SequenceVerdict::kFirst;
  }

  bool have_ = false;
  std::uint16_t newest_ = 0;
  std::bitset<kWindow> seen_;  ///< bit i: newest - i arrived
  bool probation_ = false;
  std::uint16_t probation_next_ = 0;
  SequenceCounters c_;
};

}  // namespace fsvf::link
