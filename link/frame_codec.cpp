#include "link/frame_codec.hpp"

#include <algorithm>
#include <cstring>

#include "link/crc32.hpp"

namespace fsvf::link {
namespace {

std::uint16_t Rd16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t Rd32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void Wr16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFU);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void Wr32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU);
}

}  // namespace

std::size_t EncodeFrame(std::uint8_t id, std::uint16_t seq, std::span<const std::uint8_t> payload,
                        std::span<std::uint8_t> out, std::uint8_t version) {
  const std::size_t n = kFrameOverhead + payload.size();
  if (payload.size() > kMaxPayload || out.size() < n) return 0;
  std::uint8_t* p = out.data();
  p[0] = kSync0;
  p[1] = kSync1;
  p[2] = version;
  p[3] = id;
  Wr16(p + 4, seq);
  Wr16(p + 6, static_cast<std::uint16_t>(payload.size()));
  if (!payload.empty() && payload.data() != p + kHeaderSize) {
    std::memmove(p + kHeaderSize, payload.data(), payload.size());
  }
  Wr32(p + kHeaderSize + payload.size(), Crc32c({p + 2, kHeaderSize - 2 + payload.size()}));
  return n;
}

bool FixUpCrc(std::span<std::uint8_t> frame) {
  if (frame.size() < kFrameOverhead) return false;
  const std::size_t len = Rd16(frame.data() + 6);
  if (frame.size() < kFrameOverhead + len) return false;
  Wr32(frame.data() + kHeaderSize + len, Crc32c({frame.data() + 2, kHeaderSize - 2 + len}));
  return true;
}

std::size_t FrameDecoder::Feed(std::span<const std::uint8_t> bytes) {
  if (head_ > 0 && tail_ + bytes.size() > buf_.size()) {
    std::memmove(buf_.data(), buf_.data() + head_, tail_ - head_);
    tail_ -= head_;
    head_ = 0;
  }
  const std::size_t n = std::min(bytes.size(), buf_.size() - tail_);
  if (n > 0) std::memcpy(buf_.data() + tail_, bytes.data(), n);
  tail_ += n;
  counters_.bytes_in += n;
  return n;
}

void FrameDecoder::Discard(std::size_t n) {
  if (in_sync_) {
    ++counters_.resyncs;
    in_sync_ = false;
  }
  head_ += n;
  counters_.bytes_discarded += n;
}

DecodeStatus FrameDecoder::Next(Frame& out) {
  // Hunt for the sync word; a lone trailing sync0 may be the start of the next one.
  while (tail_ - head_ >= 1) {
    if (buf_[head_] == kSync0 && (tail_ - head_ < 2 || buf_[head_ + 1] == kSync1)) break;
    Discard(1);
  }
  const std::size_t avail = tail_ - head_;
  if (avail < kHeaderSize) return DecodeStatus::kNeedMore;
  const std::uint8_t* p = buf_.data() + head_;
  const std::size_t len = Rd16(p + 6);
  if (len > kMaxPayload) {
    ++counters_.bad_length;
    Discard(1);
    return DecodeStatus::kBadLength;
  }
  const std::size_t size = kFrameOverhead + len;
  if (avail < size) return DecodeStatus::kNeedMore;
  if (Crc32c({p + 2, kHeaderSize - 2 + len}) != Rd32(p + kHeaderSize + len)) {
    ++counters_.crc_failures;
    Discard(1);  // not the whole claimed frame: a real frame may start inside it
    return DecodeStatus::kCrcError;
  }
  // From here the bytes are what the peer sent: reject whole frames that we cannot use.
  if (p[2] != kFrameVersion) {
    ++counters_.bad_version;
    Discard(size);
    return DecodeStatus::kBadVersion;
  }
  const std::uint16_t expected = ids_[p[3]];
  if (expected == 0) {
    ++counters_.unknown_id;
    Discard(size);
    return DecodeStatus::kUnknownId;
  }
  if (expected != len) {
    ++counters_.bad_length;
    Discard(size);
    return DecodeStatus::kBadLength;
  }
  const std::uint16_t seq = Rd16(p + 4);
  out.version = p[2];
  out.id = p[3];
  out.seq = seq;
  out.payload = {p + kHeaderSize, len};
  head_ += size;
  in_sync_ = true;
  ++counters_.frames_accepted;
  counters_.bytes_accepted += size;
  return DecodeStatus::kFrame;
}

}  // namespace fsvf::link
