// libFuzzer target for the link decoder and, behind a valid CRC, the message deserialisers.
//
// First byte selects the mode:
//   even: "CRC fixed up": [id][len lo][len hi][payload...] is laid out as a frame whose length field
//         says len (which may lie about the bytes that follow), the CRC is recomputed, and the frame is
//         decoded and deserialised. This reaches the code that trusts length and enum fields, which raw
//         bytes almost never do (a random CRC passes 1 time in 2^32).
//   odd:  raw byte stream fed in chunks of ((mode >> 1) % 32) + 1 bytes.
// Invariants checked (abort on violation): byte accounting of the decoder; every accepted frame
// deserialises or is refused with a status; a deserialised message re-serialises to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <variant>

#include "link/frame_codec.hpp"
#include "link/handshake.hpp"
#include "link/message_codec.hpp"

namespace {

using namespace fsvf::link;

void Require(bool ok) {
  if (!ok) std::abort();
}

void Consume(FrameDecoder& dec) {
  Frame f;
  for (DecodeStatus st; (st = dec.Next(f)) != DecodeStatus::kNeedMore;) {
    if (st != DecodeStatus::kFrame) continue;
    Require(f.payload.size() <= kMaxPayload);
    AnyMessage m;
    if (DecodeMessage(f, m) != MessageStatus::kOk) continue;
    std::uint8_t again[kMaxFrameSize];
    const std::size_t n = EncodeAny(m, f.seq, again);
    Require(n == f.payload.size() + kFrameOverhead);
    Require(std::memcmp(again + kHeaderSize, f.payload.data(), f.payload.size()) == 0);
    if (const auto* hs = std::get_if<fsvf::msg::Handshake>(&m)) {
      HandshakeMachine hm(HandshakeParams{});
      hm.OnPeer(*hs, 0);
      Require(hm.Done());
    }
  }
  const DecoderCounters& c = dec.Counters();
  Require(c.bytes_in == c.bytes_accepted + c.bytes_discarded + dec.Buffered());
}

void Feed(FrameDecoder& dec, const std::uint8_t* data, std::size_t size, std::size_t chunk) {
  std::size_t pos = 0;
  while (pos < size) {
    const std::size_t n = size - pos < chunk ? size - pos : chunk;
    std::size_t fed = 0;
    while (fed < n) {
      fed += dec.Feed({data + pos + fed, n - fed});
      Consume(dec);
    }
    pos += n;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  ++data;
  --size;
  FrameDecoder dec(MessageIdTable());
  if ((mode & 1U) != 0) {
    Feed(dec, data, size, static_cast<std::size_t>((mode >> 1) % 32) + 1);
    return 0;
  }
  if (size < 3) return 0;
  std::uint8_t frame[kMaxFrameSize + 64] = {};
  const std::size_t body = size - 3 < kMaxPayload + 32 ? size - 3 : kMaxPayload + 32;
  frame[0] = kSync0;
  frame[1] = kSync1;
  frame[2] = kFrameVersion;
  frame[3] = data[0];
  frame[4] = static_cast<std::uint8_t>(mode);
  frame[5] = 0;
  frame[6] = data[1];
  frame[7] = data[2];
  std::memcpy(frame + kHeaderSize, data + 3, body);
  std::size_t total = kHeaderSize + body;
  const std::size_t claimed = static_cast<std::size_t>(data[1]) | (static_cast<std::size_t>(data[2]) << 8);
  if (claimed <= kMaxPayload && kFrameOverhead + claimed <= sizeof frame) {
    total = std::max(total, kFrameOverhead + claimed);
    Require(FixUpCrc({frame, total}));
  }
  Feed(dec, frame, total, total);
  return 0;
}
