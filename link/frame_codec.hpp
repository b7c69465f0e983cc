#pragma once
// Byte-level frame codec: pure, no I/O, no allocation (fixed buffers).
//
// Frame (little-endian), 12 bytes of overhead:
//   0  sync0 0xA5 | 1 sync1 0x5A | 2 version | 3 message id | 4-5 sequence | 6-7 payload length
//   8 .. 8+len-1 payload | 8+len .. 8+len+3 CRC-32C over bytes 2 .. 8+len-1 (header after sync + payload)
// The streaming decoder accepts arbitrary chunks, resynchronises after garbage by rescanning from the
// byte after a rejected sync (so a good frame hidden behind a corrupted header is still found) and
// reports one status per event. What the sequence numbers say is the endpoint's to judge, after the
// message's values are checked too (link/sequence_tracker.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace fsvf::link {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::uint8_t kFrameVersion = 1;  ///< frame format version (message layouts: schema hash)
inline constexpr std::size_t kHeaderSize = 8;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kFrameOverhead = kHeaderSize + kCrcSize;
inline constexpr std::size_t kMaxPayload = 256;
inline constexpr std::size_t kMaxFrameSize = kFrameOverhead + kMaxPayload;

/// Writes one frame; returns its size, or 0 if the payload exceeds kMaxPayload or `out` is too small.
std::size_t EncodeFrame(std::uint8_t id, std::uint16_t seq, std::span<const std::uint8_t> payload,
                        std::span<std::uint8_t> out, std::uint8_t version = kFrameVersion);
/// Recomputes the CRC of a frame already laid out in `frame` (fuzzing, tests). Returns false if the
/// length field does not fit `frame`.
bool FixUpCrc(std::span<std::uint8_t> frame);

/// Expected payload length per message id; 0 = unknown id.
using IdTable = std::array<std::uint16_t, 256>;

enum class DecodeStatus : std::uint8_t {
  kNeedMore,    ///< no complete event in the buffered bytes: Feed more
  kFrame,       ///< a valid frame (CRC, version, id and length checked)
  kCrcError,    ///< a sync + header whose CRC failed: 1 byte discarded, rescanning
  kBadLength,   ///< length > kMaxPayload (before CRC) or not the id's length (after CRC)
  kBadVersion,  ///< valid CRC, other frame version: frame skipped
  kUnknownId,   ///< valid CRC, id not in the IdTable: frame skipped
};

struct Frame {
  std::uint8_t version = 0;
  std::uint8_t id = 0;
  std::uint16_t seq = 0;
  std::span<const std::uint8_t> payload;  ///< points into the decoder: valid until the next Feed/Next
};

struct DecoderCounters {
  std::uint64_t bytes_in = 0;         ///< bytes accepted by Feed
  std::uint64_t bytes_accepted = 0;   ///< bytes of accepted frames
  std::uint64_t bytes_discarded = 0;  ///< bytes skipped: garbage, rejected headers, rejected frames
  std::uint64_t frames_accepted = 0;
  std::uint64_t crc_failures = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t bad_version = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t resyncs = 0;           ///< times the decoder lost sync (start of a discard run)
};

class FrameDecoder {
 public:
  static constexpr std::size_t kBufferSize = 4 * kMaxFrameSize;

  explicit FrameDecoder(const IdTable& ids) : ids_(ids) {}

  /// Copies as many bytes as fit; returns how many (call Next until kNeedMore, then Feed the rest).
  std::size_t Feed(std::span<const std::uint8_t> bytes);
  /// Processes buffered bytes up to the next event.
  DecodeStatus Next(Frame& out);

  [[nodiscard]] const DecoderCounters& Counters() const { return counters_; }
  [[nodiscard]] std::size_t Buffered() const { return tail_ - head_; }

 private:
  void Discard(std::size_t n);

  IdTable ids_;
  std::array<std::uint8_t, kBufferSize> buf_{};
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  bool in_sync_ = true;
  DecoderCounters counters_;
};

}  // namespace fsvf::link
