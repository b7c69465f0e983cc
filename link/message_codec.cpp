#include "link/message_codec.hpp"

namespace fsvf::link {
namespace {

IdTable MakeIdTable() {
  IdTable t{};
  for (const MessageDesc& m : kMessages) {
    t[static_cast<std::uint8_t>(m.id)] = static_cast<std::uint16_t>(PayloadSize(m));
  }
  return t;
}

template <class Msg>
MessageStatus DecodeAs(const Frame& frame, AnyMessage& out, std::size_t* bad_field) {
  Msg m{};
  switch (Deserialize(frame.payload, m, bad_field)) {
    case DeserializeStatus::kOk:
      out = m;
      return MessageStatus::kOk;
    case DeserializeStatus::kBadLength:
      return MessageStatus::kBadLength;
    case DeserializeStatus::kBadValue:
      return MessageStatus::kBadValue;
  }
  return MessageStatus::kBadLength;
}

}  // namespace

const IdTable& MessageIdTable() {
  static const IdTable table = MakeIdTable();
  return table;
}

std::size_t EncodeAny(const AnyMessage& m, std::uint16_t seq, std::span<std::uint8_t> out) {
  return std::visit([&](const auto& x) { return EncodeMessage(x, seq, out); }, m);
}

MessageStatus DecodeMessage(const Frame& frame, AnyMessage& out, std::size_t* bad_field) {
  switch (frame.id) {
    case static_cast<std::uint8_t>(msg::MsgId::kSensorFrame):
      return DecodeAs<msg::SensorFrame>(frame, out, bad_field);
    case static_cast<std::uint8_t>(msg::MsgId::kActuatorCommand):
      return DecodeAs<msg::ActuatorCommand>(frame, out, bad_field);
    case static_cast<std::uint8_t>(msg::MsgId::kHandshake):
      return DecodeAs<msg::Handshake>(frame, out, bad_field);
    default:
      return MessageStatus::kUnknownId;
  }
}

}  // namespace fsvf::link
