#pragma once
// Messages <-> frames: serialise through the field table, then frame (and the reverse).
#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>

#include "common/msg/messages.hpp"
#include "link/frame_codec.hpp"
#include "link/schema.hpp"

namespace fsvf::link {

using AnyMessage = std::variant<msg::SensorFrame, msg::ActuatorCommand, msg::Handshake>;

/// Payload length of every message of kMessages; everything else is an unknown id.
[[nodiscard]] const IdTable& MessageIdTable();

/// Serialises and frames `m`; returns the frame size or 0 if `out` is too small.
template <class Msg>
std::size_t EncodeMessage(const Msg& m, std::uint16_t seq, std::span<std::uint8_t> out) {
  if (out.size() < kFrameOverhead + PayloadSize(DescOf<Msg>())) return 0;
  const std::size_t n = Serialize(m, out.subspan(kHeaderSize));
  return EncodeFrame(static_cast<std::uint8_t>(Msg::kId), seq, out.subspan(kHeaderSize, n), out);
}
std::size_t EncodeAny(const AnyMessage& m, std::uint16_t seq, std::span<std::uint8_t> out);

enum class MessageStatus : std::uint8_t { kOk, kUnknownId, kBadLength, kBadValue };

/// Deserialises an accepted frame. `bad_field` receives the field index on kBadValue.
MessageStatus DecodeMessage(const Frame& frame, AnyMessage& out, std::size_t* bad_field = nullptr);

}  // namespace fsvf::link
