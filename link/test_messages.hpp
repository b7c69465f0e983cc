#pragma once
// Test helpers: random messages (fixed seeds) with awkward doubles, bit-exact comparison.
#include <bit>
#include <cstdint>
#include <cstddef>
#include <cstring>
#include <limits>
#include <random>

#include "common/msg/messages.hpp"
#include "link/message_codec.hpp"

namespace fsvf::link::testing {

/// Cheap, well-mixed generator (seeding an mt19937_64 per frame would dominate the channel test).
struct SplitMix64 {
  using result_type = std::uint64_t;
  std::uint64_t state;
  explicit SplitMix64(std::uint64_t seed) : state(seed) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~0ULL; }
  result_type operator()() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
};

/// Doubles that break naive serialisers: NaN payloads, -0.0, denormals, infinities, extremes.
template <class Rng>
double AwkwardDouble(Rng& rng) {
  switch (rng() % 10) {
    case 0: return std::bit_cast<double>(0x7FF0000000000001ULL | (rng() & 0x000FFFFFFFFFFFFEULL));  // sNaN-ish payload
    case 1: return std::bit_cast<double>(0xFFF8000000000000ULL | (rng() & 0x0007FFFFFFFFFFFFULL));  // -qNaN payload
    case 2: return -0.0;
    case 3: return std::bit_cast<double>(rng() & 0x000FFFFFFFFFFFFFULL);  // denormal (or +0)
    case 4: return std::numeric_limits<double>::infinity();
    case 5: return -std::numeric_limits<double>::max();
    default: return std::bit_cast<double>(rng());  // any bit pattern
  }
}

template <class Rng>
void Fill(double* d, int n, Rng& rng) {
  for (int i = 0; i < n; ++i) d[i] = AwkwardDouble(rng);
}

template <class Rng>
msg::SensorFrame RandomSensorFrame(Rng& rng) {
  msg::SensorFrame m;
  m.t_ns = static_cast<TimeNs>(rng());
  Fill(m.r_I_m, 3, rng);
  Fill(m.v_I_mps, 3, rng);
  Fill(m.q_BI, 4, rng);
  Fill(m.w_B_radps, 3, rng);
  Fill(&m.mass_kg, 1, rng);
  Fill(&m.thrust_N, 1, rng);
  Fill(&m.thrust_min_N, 1, rng);
  Fill(&m.thrust_max_N, 1, rng);
  Fill(&m.vane_max_rad, 1, rng);
  m.engine_state = static_cast<msg::EngineState>(rng() % 4);
  m.on_ground = static_cast<std::uint8_t>(rng() % 2);
  m.touchdown = static_cast<std::uint8_t>(rng() % 2);
  m.end_of_run = static_cast<std::uint8_t>(rng() % 2);
  m.step = static_cast<std::uint32_t>(rng());
  return m;
}

template <class Rng>
msg::ActuatorCommand RandomActuatorCommand(Rng& rng) {
  msg::ActuatorCommand m;
  m.t_ns = static_cast<TimeNs>(rng());
  Fill(&m.thrust_cmd_N, 1, rng);
  Fill(&m.vane_pitch_rad, 1, rng);
  Fill(&m.vane_yaw_rad, 1, rng);
  Fill(&m.vane_roll_rad, 1, rng);
  m.engine = static_cast<msg::EngineRequest>(rng() % 3);
  m.mode = static_cast<std::int8_t>(static_cast<int>(rng() % 6) - 1);
  m.reserved[0] = static_cast<std::uint8_t>(rng());
  m.reserved[1] = static_cast<std::uint8_t>(rng());
  m.step = static_cast<std::uint32_t>(rng());
  return m;
}

template <class Rng>
msg::Handshake RandomHandshake(Rng& rng) {
  msg::Handshake m;
  m.t_ns = static_cast<TimeNs>(rng());
  m.schema_hash = static_cast<std::uint32_t>(rng());
  m.sensor_frame_hash = static_cast<std::uint32_t>(rng());
  m.actuator_command_hash = static_cast<std::uint32_t>(rng());
  m.role = static_cast<std::uint8_t>(1 + rng() % 2);
  m.mode = static_cast<std::uint8_t>(1 + rng() % 2);
  m.reserved[0] = static_cast<std::uint8_t>(rng());
  m.reserved[1] = static_cast<std::uint8_t>(rng());
  m.period_ns = static_cast<std::uint32_t>(rng());
  return m;
}

template <class Rng>
AnyMessage RandomMessage(Rng& rng) {
  switch (rng() % 5) {
    case 0: case 1: return RandomSensorFrame(rng);
    case 2: case 3: return RandomActuatorCommand(rng);
    default: return RandomHandshake(rng);
  }
}

/// Bit-exact equality of every member, independent of the field table: memcmp of the struct up to
/// the end of its last member (Handshake has 4 bytes of tail padding, the others none).
inline bool BitEqual(const msg::SensorFrame& a, const msg::SensorFrame& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
inline bool BitEqual(const msg::ActuatorCommand& a, const msg::ActuatorCommand& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
inline bool BitEqual(const msg::Handshake& a, const msg::Handshake& b) {
  return std::memcmp(&a, &b, offsetof(msg::Handshake, period_ns) + sizeof a.period_ns) == 0;
}
inline bool BitEqual(const AnyMessage& a, const AnyMessage& b) {
  if (a.index() != b.index()) return false;
  return std::visit([&](const auto& x) { return BitEqual(x, std::get<std::decay_t<decltype(x)>>(b)); }, a);
}

}  // namespace fsvf::link::testing
