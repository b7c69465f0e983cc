#pragma once
// The line emulator's pure core: one direction of an RS232 line (8N1: 10 bits on the wire per
// byte) between the two SVF processes. Bytes handed over at time t wait for the transmitter
// (queue delay), take 10/baud s each on the wire, then arrive `latency + U[0, jitter)` later
// (one draw per chunk: a datagram or one write; arrivals never overtake each other, as on a wire).
// On the way each data bit flips with probability `ber` and each byte is lost with probability
// `drop` (a framing error at the receiver); both from a seeded generator, so a run is repeatable.
// The transmit queue holds `queue_bytes`: a byte handed over to a full queue is lost and counted
// (the OS serial buffer a non-blocking writer fills when the line is slower than the traffic).
// No clock, no I/O: the caller passes the times (facility/line/line_main.cpp is the adapter).
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "common/time/time.hpp"

namespace fsvf::line {

struct LineParams {
  double baud = 921600.0;     ///< bits/s on the wire; 10 bits per byte (start, 8 data, stop)
  double ber = 0.0;           ///< probability that a data bit flips
  double drop = 0.0;          ///< probability that a byte is lost
  double latency_s = 0.0;     ///< fixed delay after the last bit of a byte
  double jitter_s = 0.0;      ///< extra delay, uniform in [0, jitter_s), one draw per chunk
  std::int64_t queue_bytes = 4096;  ///< transmit buffer; bytes beyond it are lost (overflow)
  std::uint64_t seed = 1;
};

/// Parses "baud=921600,ber=1e-6,drop=0,latency_ms=0.5,jitter_ms=0.2,queue_bytes=4096,seed=1"
/// (every key optional); throws std::invalid_argument naming the key and the reason.
[[nodiscard]] LineParams ParseLineParams(const std::string& text);

struct LineStats {
  std::int64_t chunks_in = 0;
  std::int64_t bytes_in = 0;        ///< handed over by the sender
  std::int64_t bytes_out = 0;       ///< delivered to the receiver (a datagram with its last byte)
  std::int64_t bits_flipped = 0;
  std::int64_t bytes_dropped = 0;   ///< lost on the line (drop)
  std::int64_t bytes_overflow = 0;  ///< lost at a full transmit queue
  std::int64_t chunks_queued = 0;   ///< chunks with at least one byte in the queue
  double queue_delay_max_s = 0.0;   ///< a chunk's wait until its first bit went out
  double queue_delay_sum_s = 0.0;   ///< over chunks_queued
  std::int64_t queue_depth_max = 0; ///< bytes waiting, at hand-over
};

/// Uniform [0, 1) from 53 bits of a SplitMix64 stream: portable and reproducible (std::
/// distributions are implementation-defined).
class LineRandom {
 public:
  explicit LineRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next();
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Trials until the next success of probability p, p in (0, 1): geometric, >= 1.
  std::int64_t Geometric(double p);

 private:
  std::uint64_t state_;
};

class LineDirection {
 public:
  explicit LineDirection(const LineParams& p, std::uint64_t stream = 0);

  /// Hands `bytes` to the line at `now` (one chunk).
  void Push(TimeNs now, const std::vector<std::uint8_t>& bytes);
  /// Byte stream receiver (a serial port): every byte that has arrived by `now`, in order.
  [[nodiscard]] std::vector<std::uint8_t> PopBytes(TimeNs now);
  /// Datagram receiver (UDP): every chunk whose last byte has arrived by `now`, with its surviving
  /// bytes (a chunk all of whose bytes were lost delivers nothing).
  [[nodiscard]] std::vector<std::vector<std::uint8_t>> PopChunks(TimeNs now);
  /// When the next byte (or chunk end, `chunks`) arrives; nullopt when nothing is on the way.
  [[nodiscard]] std::optional<TimeNs> NextArrival(bool chunks) const;

  [[nodiscard]] const LineStats& Stats() const { return stats_; }
  /// 10 bits at `baud`, ns (not rounded).
  [[nodiscard]] double ByteTimeNs() const { return byte_ns_; }

 private:
  struct Byte {
    TimeNs arrival;
    std::uint8_t value;
    bool last_of_chunk;
  };
  void Corrupt(std::uint8_t& b);

  LineParams p_;
  double byte_ns_;
  double tx_free_ns_ = 0.0;   // when the transmitter finishes the bytes queued so far
  TimeNs last_arrival_ = 0;
  std::int64_t bits_to_flip_;  // data bits until the next flip (geometric skip)
  std::int64_t bytes_to_drop_;
  LineRandom rng_;
  std::deque<Byte> on_line_;
  std::vector<std::uint8_t> partial_;  // PopChunks: bytes of the chunk being received
  LineStats stats_;
};

}  // namespace fsvf::line
