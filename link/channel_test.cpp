// 10^6 frames through a simulated noisy channel, with the golden copy of every frame sent.
//
// Accounting, per sent frame i (exact, no tolerance):
//   intact   the channel delivered every byte of frame i unchanged   -> must be accepted, bit-exact
//   rejected the channel changed it (bit errors, dropped bytes, overwritten bursts) -> must not be
//            accepted; the decoder rejects it (CRC, length) or never finds its sync (bytes discarded)
//   lost     the channel erased it whole                                -> never seen
//   sent = accepted + rejected + lost, accepted == intact, and the decoder's sequence-gap count of
//   missing frames == rejected + lost (plus the trailing frames after the last accepted one).
// Garbage bursts between frames damage no frame (they are counted as discarded bytes).
// Every accepted frame is compared with the golden copy regenerated from its index: a corrupted frame
// accepted would fail the test.
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "link/frame_codec.hpp"
#include "link/message_codec.hpp"
#include "link/sequence_tracker.hpp"
#include "link/test_messages.hpp"

using namespace fsvf;
using namespace fsvf::link;
using fsvf::link::testing::RandomMessage;

namespace {

struct ChannelParams {
  double ber = 0;             ///< independent bit flips
  double byte_drop = 0;       ///< per byte
  double burst_per_frame = 0; ///< probability of a burst overwriting 1..64 bytes of a frame
  double erase_frame = 0;     ///< whole frame lost
  double garbage_per_frame = 0;  ///< random bytes (1..100) inserted between frames
};

struct Tally {
  std::uint64_t sent = 0, intact = 0, rejected = 0, lost = 0;
  std::uint64_t accepted = 0, corrupted_accepted = 0, garbage_bytes = 0;
  DecoderCounters dec;
  SequenceTracker seq;  ///< fed every accepted frame, as the endpoint does
  SequenceCounters seq_counters;
  std::uint64_t inferred_lost = 0;
};

// Golden frame i: regenerated on demand from the index (a stored copy would be ~150 MB).
std::size_t GoldenFrame(std::uint64_t i, std::uint8_t* out) {
  testing::SplitMix64 rng(i * 0xD1B54A32D192ED03ULL + 12345);
  return EncodeAny(RandomMessage(rng), static_cast<std::uint16_t>(i), {out, kMaxFrameSize});
}

Tally RunChannel(std::uint64_t n_frames, const ChannelParams& p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // Distance to the next bit error: geometric, so 10^9 bits cost ~10^6 draws at BER 1e-3.
  std::geometric_distribution<std::uint64_t> next_error(p.ber > 0 ? p.ber : 0.5);
  std::uint64_t bits_to_error = p.ber > 0 ? next_error(rng) : ~0ULL;
  std::geometric_distribution<std::uint64_t> next_drop(p.byte_drop > 0 ? p.byte_drop : 0.5);
  std::uint64_t bytes_to_drop = p.byte_drop > 0 ? next_drop(rng) : ~0ULL;

  FrameDecoder dec(MessageIdTable());
  Tally t;
  std::vector<std::uint8_t> out;
  out.reserve(1 << 16);
  std::uint8_t frame[kMaxFrameSize];
  std::uint8_t golden[kMaxFrameSize];
  std::int64_t last_index = -1;

  auto drain = [&]() {
    std::size_t pos = 0;
    while (pos < out.size()) {
      const std::size_t chunk = std::min<std::size_t>(out.size() - pos, 1 + rng() % 700);
      std::size_t fed = 0;
      while (fed < chunk) {
        fed += dec.Feed({out.data() + pos + fed, chunk - fed});
        Frame f;
        for (DecodeStatus st; (st = dec.Next(f)) != DecodeStatus::kNeedMore;) {
          if (st != DecodeStatus::kFrame) continue;
          ++t.accepted;
          // The smallest index after the last accepted one with this sequence number.
          std::int64_t idx = last_index + 1;
          idx += static_cast<std::uint16_t>(f.seq - static_cast<std::uint16_t>(idx));
          const std::size_t gn = GoldenFrame(static_cast<std::uint64_t>(idx), golden);
          AnyMessage m;
          const bool ok = idx < static_cast<std::int64_t>(t.sent) && f.id == golden[3] &&
                          f.payload.size() + kFrameOverhead == gn &&
                          std::memcmp(f.payload.data(), golden + kHeaderSize, f.payload.size()) == 0 &&
                          DecodeMessage(f, m) == MessageStatus::kOk;
          if (!ok) ++t.corrupted_accepted;
          (void)t.seq.OnFrame(f.seq);
          last_index = idx;
        }
      }
      pos += chunk;
    }
    out.clear();
  };

  for (std::uint64_t i = 0; i < n_frames; ++i) {
    const std::size_t n = GoldenFrame(i, frame);
    ++t.sent;
    if (p.garbage_per_frame > 0 && u01(rng) < p.garbage_per_frame) {
      const std::size_t g = 1 + rng() % 100;
      for (std::size_t k = 0; k < g; ++k) out.push_back(rng() % 3 == 0 ? kSync0 : static_cast<std::uint8_t>(rng()));
      t.garbage_bytes += g;
    }
    if (p.erase_frame > 0 && u01(rng) < p.erase_frame) {
      ++t.lost;
      continue;
    }
    bool damaged = false;
    if (p.burst_per_frame > 0 && u01(rng) < p.burst_per_frame) {
      const std::size_t start = rng() % n;
      const std::size_t len = std::min<std::size_t>(1 + rng() % 64, n - start);
      for (std::size_t k = start; k < start + len; ++k) frame[k] = static_cast<std::uint8_t>(rng());
      std::uint8_t g2[kMaxFrameSize];
      GoldenFrame(i, g2);
      damaged = std::memcmp(frame, g2, n) != 0;  // a random byte may equal the original
    }
    for (std::size_t k = 0; k < n; ++k) {
      std::uint8_t b = frame[k];
      if (bits_to_error < 8) {
        // Possibly several errors in this byte.
        while (bits_to_error < 8) {
          b = static_cast<std::uint8_t>(b ^ (1U << bits_to_error));
          damaged = true;
          bits_to_error += 1 + next_error(rng);
        }
      }
      bits_to_error -= 8;
      if (bytes_to_drop == 0) {
        damaged = true;
        bytes_to_drop = next_drop(rng);
        continue;
      }
      --bytes_to_drop;
      out.push_back(b);
    }
    if (damaged) {
      ++t.rejected;
    } else {
      ++t.intact;
    }
    if (out.size() > 60000) drain();
  }
  drain();
  t.dec = dec.Counters();
  t.seq_counters = t.seq.Counters();
  // Frames after the last accepted one are missing too, but no later sequence number reveals them.
  t.inferred_lost = t.seq_counters.Lost() + (n_frames - 1 - static_cast<std::uint64_t>(last_index));
  return t;
}

void CheckReconciles(const Tally& t, std::uint64_t n, const char* what) {
  std::printf("[link] %s: sent %llu = accepted %llu + rejected %llu + lost %llu; corrupted accepted %llu; "
              "crc %llu, bad length %llu, resyncs %llu, discarded %llu B, gaps %llu, inferred lost %llu\n",
              what, static_cast<unsigned long long>(t.sent), static_cast<unsigned long long>(t.accepted),
              static_cast<unsigned long long>(t.rejected), static_cast<unsigned long long>(t.lost),
              static_cast<unsigned long long>(t.corrupted_accepted),
              static_cast<unsigned long long>(t.dec.crc_failures),
              static_cast<unsigned long long>(t.dec.bad_length), static_cast<unsigned long long>(t.dec.resyncs),
              static_cast<unsigned long long>(t.dec.bytes_discarded),
              static_cast<unsigned long long>(t.seq_counters.gaps),
              static_cast<unsigned long long>(t.inferred_lost));
  INFO("sent " << t.sent << " intact " << t.intact << " rejected " << t.rejected << " lost " << t.lost
               << " accepted " << t.accepted << " crc " << t.dec.crc_failures << " bad_len "
               << t.dec.bad_length << " discarded " << t.dec.bytes_discarded << " gaps "
               << t.seq_counters.gaps << " inferred lost " << t.inferred_lost);
  CHECK(t.sent == n);
  CHECK(t.corrupted_accepted == 0);
  CHECK(t.sent == t.accepted + t.rejected + t.lost);
  CHECK(t.accepted == t.intact);
  CHECK(t.dec.frames_accepted == t.accepted);
  CHECK(t.inferred_lost == t.rejected + t.lost);
  CHECK(t.seq_counters.resets == 0);
  CHECK(t.seq_counters.duplicates == 0);
  CHECK(t.seq_counters.late == 0);
  CHECK(t.dec.bytes_in == t.dec.bytes_accepted + t.dec.bytes_discarded);  // nothing left buffered
  // Damaged frames whose header survived are rejected by CRC or length check: never more rejects
  // than discarded bytes, and at least some at these rates.
  CHECK(t.dec.crc_failures + t.dec.bad_length <= t.dec.bytes_discarded);
}

}  // namespace

TEST_CASE("10^6 frames at BER 1e-4: no corrupted frame accepted, counters reconcile exactly",
          "[link][channel]") {
  const Tally t = RunChannel(1'000'000, {.ber = 1e-4}, 1);
  CheckReconciles(t, 1'000'000, "BER 1e-4");
  CHECK(t.rejected > 50'000);  // ~1200 bits/frame: about 11 % of the frames hit
  CHECK(t.dec.crc_failures > 0);
}

TEST_CASE("10^6 frames at BER 1e-3: no corrupted frame accepted, counters reconcile exactly",
          "[link][channel]") {
  const Tally t = RunChannel(1'000'000, {.ber = 1e-3}, 2);
  CheckReconciles(t, 1'000'000, "BER 1e-3");
  CHECK(t.rejected > 500'000);  // most frames hit at this rate
  CHECK(t.intact > 200'000);
}

TEST_CASE("10^6 frames with byte drops, bursts, erased frames and garbage: exact reconciliation",
          "[link][channel]") {
  const Tally t = RunChannel(
      1'000'000,
      {.ber = 1e-5, .byte_drop = 2e-5, .burst_per_frame = 1e-3, .erase_frame = 1e-3, .garbage_per_frame = 1e-3},
      3);
  CheckReconciles(t, 1'000'000, "drops+bursts+erasures+garbage");
  CHECK(t.lost > 500);
  CHECK(t.garbage_bytes > 10'000);
  CHECK(t.dec.bytes_discarded >= t.garbage_bytes);
}
