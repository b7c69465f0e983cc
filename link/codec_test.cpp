// Frame codec, CRC and message serialisation: round trips, fragmentation, resync, statuses.
#include <algorithm>
#include <bit>
#include <cstring>
#include <random>
#include <string_view>
#include <vector>

#include <catch2/catch.hpp>

#include "link/crc32.hpp"
#include "link/frame_codec.hpp"
#include "link/message_codec.hpp"
#include "link/test_messages.hpp"

using namespace fsvf;
using namespace fsvf::link;
using fsvf::link::testing::RandomMessage;

namespace {

std::vector<std::uint8_t> Encode(const AnyMessage& m, std::uint16_t seq) {
  std::vector<std::uint8_t> out(kMaxFrameSize);
  out.resize(EncodeAny(m, seq, out));
  return out;
}

struct Collected {
  std::vector<AnyMessage> messages;
  std::vector<std::uint16_t> seqs;
  std::vector<DecodeStatus> statuses;  // every non-frame event
};

// Feeds `bytes` in chunks chosen by `chunk` and collects everything decoded.
template <class ChunkFn>
Collected DecodeAll(FrameDecoder& dec, const std::vector<std::uint8_t>& bytes, ChunkFn chunk) {
  Collected c;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t n = std::min(chunk(), bytes.size() - pos);
    std::size_t fed = 0;
    while (fed < n) {
      fed += dec.Feed({bytes.data() + pos + fed, n - fed});
      Frame f;
      for (DecodeStatus st; (st = dec.Next(f)) != DecodeStatus::kNeedMore;) {
        if (st == DecodeStatus::kFrame) {
          AnyMessage m;
          REQUIRE(DecodeMessage(f, m) == MessageStatus::kOk);
          c.messages.push_back(m);
          c.seqs.push_back(f.seq);
        } else {
          c.statuses.push_back(st);
        }
      }
    }
    pos += n;
  }
  return c;
}

}  // namespace

TEST_CASE("CRC-32C matches the published check value", "[link][codec]") {
  constexpr std::string_view kCheck = "123456789";
  const std::span<const std::uint8_t> bytes{reinterpret_cast<const std::uint8_t*>(kCheck.data()), kCheck.size()};
  CHECK(Crc32c(bytes) == 0xE3069283U);
  // Running CRC over two pieces equals the CRC of the whole.
  CHECK(Crc32c(bytes.subspan(4), Crc32c(bytes.subspan(0, 4))) == 0xE3069283U);
  CHECK(Crc32c({}) == 0U);
}

TEST_CASE("every message round-trips bit-exactly, including NaN payloads, -0.0 and denormals",
          "[link][codec]") {
  std::mt19937_64 rng(20261214);
  for (int i = 0; i < 3000; ++i) {
    const AnyMessage sent = RandomMessage(rng);
    const auto bytes = Encode(sent, static_cast<std::uint16_t>(i));
    REQUIRE(bytes.size() > kFrameOverhead);
    FrameDecoder dec(MessageIdTable());
    const Collected c = DecodeAll(dec, bytes, [] { return std::size_t{4096}; });
    REQUIRE(c.messages.size() == 1);
    REQUIRE(testing::BitEqual(c.messages[0], sent));
    CHECK(c.seqs[0] == static_cast<std::uint16_t>(i));
  }
  // The special values by name (the random mix above covers them statistically).
  msg::SensorFrame s;
  s.r_I_m[0] = -0.0;
  s.r_I_m[1] = std::bit_cast<double>(0x0000000000000001ULL);  // smallest denormal
  s.r_I_m[2] = std::bit_cast<double>(0x7FF4000000000ABCULL);  // signalling NaN with a payload
  s.v_I_mps[0] = std::bit_cast<double>(0xFFF8000000001234ULL);
  FrameDecoder dec(MessageIdTable());
  const Collected c = DecodeAll(dec, Encode(s, 7), [] { return std::size_t{1}; });
  REQUIRE(c.messages.size() == 1);
  const auto& r = std::get<msg::SensorFrame>(c.messages[0]);
  CHECK(std::bit_cast<std::uint64_t>(r.r_I_m[0]) == 0x8000000000000000ULL);
  CHECK(std::bit_cast<std::uint64_t>(r.r_I_m[1]) == 0x0000000000000001ULL);
  CHECK(std::bit_cast<std::uint64_t>(r.r_I_m[2]) == 0x7FF4000000000ABCULL);
  CHECK(std::bit_cast<std::uint64_t>(r.v_I_mps[0]) == 0xFFF8000000001234ULL);
}

TEST_CASE("wire layout is little-endian in table order (known-answer bytes)", "[link][codec]") {
  msg::ActuatorCommand a;
  a.t_ns = 0x0102030405060708LL;
  a.thrust_cmd_N = 1.0;  // 0x3FF0000000000000
  a.vane_pitch_rad = -2.0;  // 0xC000000000000000
  a.engine = msg::EngineRequest::kShutdown;
  a.mode = -1;
  a.step = 0xA1B2C3D4U;
  const auto f = Encode(a, 0x1234);
  REQUIRE(f.size() == kFrameOverhead + 48);
  const std::vector<std::uint8_t> header = {0xA5, 0x5A, 0x01, 0x02, 0x34, 0x12, 48, 0};
  CHECK(std::vector<std::uint8_t>(f.begin(), f.begin() + 8) == header);
  const std::uint8_t* p = f.data() + kHeaderSize;
  CHECK(p[0] == 0x08);
  CHECK(p[7] == 0x01);
  CHECK(p[8 + 6] == 0xF0);
  CHECK(p[8 + 7] == 0x3F);
  CHECK(p[16 + 7] == 0xC0);
  CHECK(p[40] == 2);
  CHECK(p[41] == 0xFF);
  CHECK(p[44] == 0xD4);
  CHECK(p[47] == 0xA1);
  const std::uint32_t crc = Crc32c({f.data() + 2, kHeaderSize - 2 + 48});
  CHECK(f[f.size() - 4] == (crc & 0xFFU));
  CHECK(f[f.size() - 1] == (crc >> 24));
}

TEST_CASE("decoder gives the same frames for 1-byte and random chunking", "[link][codec]") {
  std::mt19937_64 rng(7);
  std::vector<std::uint8_t> stream;
  std::vector<AnyMessage> sent;
  for (int i = 0; i < 500; ++i) {
    sent.push_back(RandomMessage(rng));
    const auto f = Encode(sent.back(), static_cast<std::uint16_t>(i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (int mode = 0; mode < 3; ++mode) {
    FrameDecoder dec(MessageIdTable());
    std::mt19937_64 chunks(static_cast<std::uint64_t>(mode));
    const Collected c = DecodeAll(dec, stream, [&]() -> std::size_t {
      if (mode == 0) return 1;
      if (mode == 1) return 1 + chunks() % 17;
      return 1 + chunks() % 3000;
    });
    REQUIRE(c.messages.size() == sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) REQUIRE(testing::BitEqual(c.messages[i], sent[i]));
    CHECK(c.statuses.empty());
    CHECK(dec.Counters().bytes_discarded == 0);
    for (std::size_t i = 0; i < c.seqs.size(); ++i) CHECK(c.seqs[i] == static_cast<std::uint16_t>(i));
    CHECK(dec.Counters().bytes_accepted == stream.size());
  }
}

TEST_CASE("decoder resynchronises after garbage, including fake sync words", "[link][codec]") {
  std::mt19937_64 rng(11);
  std::vector<std::uint8_t> stream;
  std::vector<AnyMessage> sent;
  std::size_t garbage = 0;
  for (int i = 0; i < 200; ++i) {
    // Garbage full of sync bytes and plausible headers with lengths up to 0xFFFF.
    const std::size_t g = rng() % 40;
    for (std::size_t k = 0; k < g; ++k) {
      const auto r = rng() % 4;
      stream.push_back(r == 0 ? kSync0 : r == 1 ? kSync1 : static_cast<std::uint8_t>(rng()));
    }
    garbage += g;
    sent.push_back(RandomMessage(rng));
    const auto f = Encode(sent.back(), static_cast<std::uint16_t>(i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  FrameDecoder dec(MessageIdTable());
  std::mt19937_64 chunks(3);
  const Collected c = DecodeAll(dec, stream, [&] { return 1 + chunks() % 64; });
  REQUIRE(c.messages.size() == sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) REQUIRE(testing::BitEqual(c.messages[i], sent[i]));
  const DecoderCounters& k = dec.Counters();
  CHECK(k.bytes_discarded == garbage);
  CHECK(k.bytes_in == k.bytes_accepted + k.bytes_discarded + dec.Buffered());
  CHECK(k.resyncs > 0);
  for (std::size_t i = 0; i < c.seqs.size(); ++i) CHECK(c.seqs[i] == static_cast<std::uint16_t>(i));
}

TEST_CASE("decoder statuses: bad length, bad version, unknown id, wrong length for the id",
          "[link][codec]") {
  FrameDecoder dec(MessageIdTable());
  Frame f;
  std::vector<std::uint8_t> buf(kMaxFrameSize + 16);
  const std::vector<std::uint8_t> payload(48, 0);

  SECTION("length beyond the maximum is rejected before waiting for it") {
    const std::uint8_t hdr[] = {kSync0, kSync1, 1, 2, 0, 0, 0x01, 0x01};  // 257
    dec.Feed(hdr);
    CHECK(dec.Next(f) == DecodeStatus::kBadLength);
    CHECK(dec.Next(f) == DecodeStatus::kNeedMore);
    CHECK(dec.Counters().bad_length == 1);
  }
  SECTION("valid CRC but another frame version") {
    const std::size_t n = EncodeFrame(2, 0, payload, buf, 2);
    dec.Feed({buf.data(), n});
    CHECK(dec.Next(f) == DecodeStatus::kBadVersion);
    CHECK(dec.Counters().bad_version == 1);
    CHECK(dec.Counters().bytes_discarded == n);
  }
  SECTION("valid CRC but an unknown id") {
    const std::size_t n = EncodeFrame(77, 0, payload, buf);
    dec.Feed({buf.data(), n});
    CHECK(dec.Next(f) == DecodeStatus::kUnknownId);
    CHECK(dec.Counters().unknown_id == 1);
  }
  SECTION("valid CRC but the payload length of another message") {
    const std::size_t n = EncodeFrame(1, 0, payload, buf);  // SensorFrame needs 160
    dec.Feed({buf.data(), n});
    CHECK(dec.Next(f) == DecodeStatus::kBadLength);
  }
  SECTION("a flipped bit is a CRC error") {
    const std::size_t n = EncodeFrame(2, 0, payload, buf);
    buf[20] ^= 0x10;
    dec.Feed({buf.data(), n});
    CHECK(dec.Next(f) == DecodeStatus::kCrcError);
    CHECK(dec.Counters().crc_failures == 1);
  }
  SECTION("an enum outside its range behind a valid CRC is refused by the deserialiser") {
    msg::ActuatorCommand a;
    const std::size_t n = EncodeMessage(a, 0, buf);
    buf[kHeaderSize + 40] = 9;  // engine request 9
    REQUIRE(FixUpCrc({buf.data(), n}));
    dec.Feed({buf.data(), n});
    REQUIRE(dec.Next(f) == DecodeStatus::kFrame);
    AnyMessage m;
    std::size_t bad = 99;
    CHECK(DecodeMessage(f, m, &bad) == MessageStatus::kBadValue);
    CHECK(DescOf<msg::ActuatorCommand>().fields[bad].name == "engine");
  }
}

TEST_CASE("encoder refuses oversize payloads and short buffers", "[link][codec]") {
  std::vector<std::uint8_t> payload(kMaxPayload + 1, 0);
  std::vector<std::uint8_t> out(kMaxFrameSize + 8);
  CHECK(EncodeFrame(1, 0, payload, out) == 0);
  payload.resize(10);
  std::vector<std::uint8_t> small(15);
  CHECK(EncodeFrame(1, 0, payload, small) == 0);
  msg::SensorFrame s;
  CHECK(EncodeMessage(s, 0, small) == 0);
}

TEST_CASE("a payload of exactly the maximum length round-trips; one byte more is refused",
          "[link][codec]") {
  IdTable ids{};
  ids[42] = static_cast<std::uint16_t>(kMaxPayload);
  ids[43] = static_cast<std::uint16_t>(kMaxPayload + 1);  // an id whose length the frame cannot carry
  std::vector<std::uint8_t> payload(kMaxPayload);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7 + 1);
  std::vector<std::uint8_t> buf(kMaxFrameSize + 1);

  const std::size_t n = EncodeFrame(42, 513, payload, buf);
  REQUIRE(n == kMaxFrameSize);
  CHECK(buf[6] == (kMaxPayload & 0xFFU));
  CHECK(buf[7] == (kMaxPayload >> 8));
  FrameDecoder dec(ids);
  CHECK(dec.Feed({buf.data(), n}) == n);
  Frame f;
  REQUIRE(dec.Next(f) == DecodeStatus::kFrame);
  CHECK(f.id == 42);
  CHECK(f.seq == 513);
  REQUIRE(f.payload.size() == kMaxPayload);
  CHECK(std::equal(f.payload.begin(), f.payload.end(), payload.begin()));
  CHECK(dec.Next(f) == DecodeStatus::kNeedMore);
  CHECK(dec.Counters().bytes_accepted == kMaxFrameSize);

  // max + 1: the encoder writes nothing; a hand-laid frame with a valid CRC is refused on its length.
  payload.push_back(0xEE);
  CHECK(EncodeFrame(43, 0, payload, buf) == 0);
  std::vector<std::uint8_t> big(kMaxFrameSize + 1, 0);
  big[0] = kSync0;
  big[1] = kSync1;
  big[2] = kFrameVersion;
  big[3] = 43;
  big[6] = static_cast<std::uint8_t>((kMaxPayload + 1) & 0xFFU);
  big[7] = static_cast<std::uint8_t>((kMaxPayload + 1) >> 8);
  REQUIRE(FixUpCrc(big));
  FrameDecoder dec2(ids);
  dec2.Feed(big);
  CHECK(dec2.Next(f) == DecodeStatus::kBadLength);
  CHECK(dec2.Counters().frames_accepted == 0);
  CHECK(dec2.Counters().bad_length == 1);
}
