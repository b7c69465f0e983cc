#pragma once
// The single field table of every link message: the serialiser, the deserialiser, the schema hash
// and the ICD tables (link_icd) are all derived from it, so they cannot drift apart.
//
// Each entry is made by FSVF_LINK_FIELD(Msg, member, unit, frame, meaning[, min, max]): name, offset,
// element type and count come from the struct itself; the table fixes the wire order and adds what the
// compiler cannot know (unit, frame, meaning, the valid range of enums and flags). CheckTable() proves
// at compile time that the table covers every member of the struct exactly once, in declaration order.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "common/msg/messages.hpp"

namespace fsvf::link {

enum class FieldType : std::uint8_t { kI64, kU32, kI8, kU8, kF64 };

[[nodiscard]] constexpr std::size_t WireSize(FieldType t) {
  switch (t) {
    case FieldType::kI64:
    case FieldType::kF64: return 8;
    case FieldType::kU32: return 4;
    case FieldType::kI8:
    case FieldType::kU8: return 1;
  }
  return 0;
}
[[nodiscard]] std::string_view TypeName(FieldType t);

/// Wire type of a C++ scalar (enums travel as their underlying type).
template <class T>
constexpr FieldType FieldTypeOf() {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_enum_v<U>) {
    return FieldTypeOf<std::underlying_type_t<U>>();
  } else if constexpr (std::is_same_v<U, double>) {
    return FieldType::kF64;
  } else if constexpr (std::is_same_v<U, std::int64_t>) {
    return FieldType::kI64;
  } else if constexpr (std::is_same_v<U, std::uint32_t>) {
    return FieldType::kU32;
  } else if constexpr (std::is_same_v<U, std::int8_t>) {
    return FieldType::kI8;
  } else if constexpr (std::is_same_v<U, std::uint8_t>) {
    return FieldType::kU8;
  } else {
    static_assert(sizeof(U) == 0, "field type not supported on the link: add it to FieldType");
  }
}

/// Elements of a member: 1 for a scalar, the product of the extents for an array.
template <class T>
constexpr std::size_t ElementCount() {
  if constexpr (std::is_array_v<T>) {
    return std::extent_v<T> * ElementCount<std::remove_extent_t<T>>();
  } else {
    return 1;
  }
}

struct FieldDesc {
  std::string_view name;
  FieldType type;
  std::uint16_t count;       ///< array length (1 for scalars)
  std::size_t offset;        ///< byte offset in the C++ struct
  std::size_t cpp_size;      ///< sizeof one element in the C++ struct
  std::string_view unit;     ///< "-" for dimensionless
  std::string_view frame;    ///< "-" if not a vector quantity
  std::string_view meaning;
  // Valid range of integer fields (enums, flags); deserialisation rejects values outside it.
  std::int64_t min = std::numeric_limits<std::int64_t>::min();
  std::int64_t max = std::numeric_limits<std::int64_t>::max();
};

struct MessageDesc {
  std::string_view name;
  msg::MsgId id;
  std::uint8_t version;
  std::size_t struct_size;
  std::size_t struct_align;
  std::span<const FieldDesc> fields;
};

#define FSVF_LINK_FIELD(Msg, member, unit, frame, meaning, ...)                                  \
  ::fsvf::link::FieldDesc {                                                                     \
    #member,                                                                                    \
        ::fsvf::link::FieldTypeOf<std::remove_all_extents_t<decltype(Msg::member)>>(),          \
        static_cast<std::uint16_t>(::fsvf::link::ElementCount<decltype(Msg::member)>()),        \
        offsetof(Msg, member), sizeof(std::remove_all_extents_t<decltype(Msg::member)>), unit,  \
        frame, meaning __VA_OPT__(, ) __VA_ARGS__                                               \
  }

inline constexpr FieldDesc kSensorFrameFields[] = {
    FSVF_LINK_FIELD(msg::SensorFrame, t_ns, "ns", "-", "sim time of the measurement"),
    FSVF_LINK_FIELD(msg::SensorFrame, r_I_m, "m", "I (UEN)", "position, origin at the takeoff pad"),
    FSVF_LINK_FIELD(msg::SensorFrame, v_I_mps, "m/s", "I (UEN)", "velocity"),
    FSVF_LINK_FIELD(msg::SensorFrame, q_BI, "-", "B->I", "attitude quaternion, scalar first"),
    FSVF_LINK_FIELD(msg::SensorFrame, w_B_radps, "rad/s", "B", "body angular rate"),
    FSVF_LINK_FIELD(msg::SensorFrame, mass_kg, "kg", "-", "mass estimate (fuel gauge)"),
    FSVF_LINK_FIELD(msg::SensorFrame, thrust_N, "N", "-", "measured engine thrust"),
    FSVF_LINK_FIELD(msg::SensorFrame, thrust_min_N, "N", "-", "currently available minimum thrust"),
    FSVF_LINK_FIELD(msg::SensorFrame, thrust_max_N, "N", "-", "currently available maximum thrust"),
    FSVF_LINK_FIELD(msg::SensorFrame, vane_max_rad, "rad", "-", "available vane deflection limit (symmetric)"),
    FSVF_LINK_FIELD(msg::SensorFrame, engine_state, "-", "-", "EngineState: 0 off, 1 starting, 2 running, 3 failed", 0, 3),
    FSVF_LINK_FIELD(msg::SensorFrame, on_ground, "-", "-", "1 while resting on a pad or the ground", 0, 1),
    FSVF_LINK_FIELD(msg::SensorFrame, touchdown, "-", "-", "1 from the touchdown event on", 0, 1),
    FSVF_LINK_FIELD(msg::SensorFrame, end_of_run, "-", "-", "1: the simulator ends the run (flight_sw closes its logs and exits)", 0, 1),
    FSVF_LINK_FIELD(msg::SensorFrame, step, "-", "-", "G&C step index k (lockstep bookkeeping)"),
};

inline constexpr FieldDesc kActuatorCommandFields[] = {
    FSVF_LINK_FIELD(msg::ActuatorCommand, t_ns, "ns", "-", "time of the sensor frame this command answers"),
    FSVF_LINK_FIELD(msg::ActuatorCommand, thrust_cmd_N, "N", "-", "engine thrust command (before vane losses)"),
    FSVF_LINK_FIELD(msg::ActuatorCommand, vane_pitch_rad, "rad", "B", "vane pair 1: jet deflection about body y"),
    FSVF_LINK_FIELD(msg::ActuatorCommand, vane_yaw_rad, "rad", "B", "vane pair 2: jet deflection about body z"),
    FSVF_LINK_FIELD(msg::ActuatorCommand, vane_roll_rad, "rad", "B", "differential deflection: roll about body x"),
    FSVF_LINK_FIELD(msg::ActuatorCommand, engine, "-", "-", "EngineRequest: 0 none, 1 start, 2 shutdown", 0, 2),
    FSVF_LINK_FIELD(msg::ActuatorCommand, mode, "-", "-", "flight mode -1..4 (logs, bookkeeping)", -1, 4),
    FSVF_LINK_FIELD(msg::ActuatorCommand, reserved, "-", "-", "reserved, sent as 0 (any value accepted)"),
    FSVF_LINK_FIELD(msg::ActuatorCommand, step, "-", "-", "echoes SensorFrame::step"),
};

inline constexpr FieldDesc kHandshakeFields[] = {
    FSVF_LINK_FIELD(msg::Handshake, t_ns, "ns", "-", "sender's time when sent"),
    FSVF_LINK_FIELD(msg::Handshake, schema_hash, "-", "-", "hash of every message layout and the frame version"),
    FSVF_LINK_FIELD(msg::Handshake, sensor_frame_hash, "-", "-", "hash of the SensorFrame layout"),
    FSVF_LINK_FIELD(msg::Handshake, actuator_command_hash, "-", "-", "hash of the ActuatorCommand layout"),
    FSVF_LINK_FIELD(msg::Handshake, role, "-", "-", "sender: 1 vehicle_sim, 2 flight_sw", 1, 2),
    FSVF_LINK_FIELD(msg::Handshake, mode, "-", "-", "1 lockstep, 2 realtime", 1, 2),
    FSVF_LINK_FIELD(msg::Handshake, reserved, "-", "-", "[0] ack: 1 once the sender has the peer's Handshake; [1] 0"),
    FSVF_LINK_FIELD(msg::Handshake, period_ns, "ns", "-", "G&C period both sides must agree on"),
    FSVF_LINK_FIELD(msg::Handshake, session_id, "-", "-", "sender's random id of this run; the two make the run id"),
};

#undef FSVF_LINK_FIELD

namespace detail {
// Counts the scalars of an aggregate (arrays count element by element through brace elision).
struct AnyScalar {
  template <class U>
  constexpr operator U() const noexcept;  // never defined: only used in unevaluated requires
};
template <class T, std::size_t... I>
constexpr bool BraceInitializable(std::index_sequence<I...>) {
  return requires { T{(void(I), AnyScalar{})...}; };
}
template <class T, std::size_t N = 0>
constexpr std::size_t ScalarCount() {
  if constexpr (N > 128) {
    return 0;
  } else if constexpr (!BraceInitializable<T>(std::make_index_sequence<N + 1>{})) {
    return N;
  } else {
    return ScalarCount<T, N + 1>();
  }
}
}  // namespace detail

/// True iff the table lists every member once, in declaration order, with no gap and no overlap.
template <class Msg, std::size_t N>
constexpr bool CheckTable(const FieldDesc (&fields)[N]) {
  std::size_t end = 0;
  std::size_t scalars = 0;
  for (const FieldDesc& f : fields) {
    if (f.offset != end) return false;  // a member missing, duplicated or out of order
    if (f.cpp_size != WireSize(f.type)) return false;
    end = f.offset + f.cpp_size * f.count;
    scalars += f.count;
  }
  const std::size_t padded = (end + alignof(Msg) - 1) / alignof(Msg) * alignof(Msg);
  return padded == sizeof(Msg) && scalars == detail::ScalarCount<Msg>();
}

static_assert(CheckTable<msg::SensorFrame>(kSensorFrameFields), "SensorFrame field table is stale");
static_assert(CheckTable<msg::ActuatorCommand>(kActuatorCommandFields),
              "ActuatorCommand field table is stale");
static_assert(CheckTable<msg::Handshake>(kHandshakeFields), "Handshake field table is stale");

template <class Msg>
constexpr MessageDesc DescOf();
template <>
constexpr MessageDesc DescOf<msg::SensorFrame>() {
  return {"SensorFrame", msg::SensorFrame::kId, msg::SensorFrame::kVersion, sizeof(msg::SensorFrame),
          alignof(msg::SensorFrame), kSensorFrameFields};
}
template <>
constexpr MessageDesc DescOf<msg::ActuatorCommand>() {
  return {"ActuatorCommand", msg::ActuatorCommand::kId, msg::ActuatorCommand::kVersion,
          sizeof(msg::ActuatorCommand), alignof(msg::ActuatorCommand), kActuatorCommandFields};
}
template <>
constexpr MessageDesc DescOf<msg::Handshake>() {
  return {"Handshake", msg::Handshake::kId, msg::Handshake::kVersion, sizeof(msg::Handshake),
          alignof(msg::Handshake), kHandshakeFields};
}

/// Every message on the link, in id order.
inline constexpr std::array<MessageDesc, 3> kMessages = {
    DescOf<msg::SensorFrame>(), DescOf<msg::ActuatorCommand>(), DescOf<msg::Handshake>()};

[[nodiscard]] constexpr std::size_t PayloadSize(const MessageDesc& m) {
  std::size_t n = 0;
  for (const FieldDesc& f : m.fields) n += WireSize(f.type) * f.count;
  return n;
}

/// Canonical text of a layout: "Name vVERSION id ID: name:type[count]:unit; ..." (what is hashed).
[[nodiscard]] std::string CanonicalSchema(const MessageDesc& m);
/// CRC-32C of CanonicalSchema(m): changes with any name, type, count, order, unit, id or version.
[[nodiscard]] std::uint32_t MessageHash(const MessageDesc& m);
/// Hash over every message's hash and the frame format version.
[[nodiscard]] std::uint32_t SchemaHash(std::span<const MessageDesc> messages);
[[nodiscard]] inline std::uint32_t SchemaHash() { return SchemaHash(kMessages); }

enum class DeserializeStatus : std::uint8_t {
  kOk,
  kBadLength,  ///< payload length differs from the layout's
  kBadValue,   ///< an enum or flag outside its documented range (field index in `bad_field`)
};

/// Writes the fields of `msg_bytes` (a struct of layout `m`) little-endian into `out`.
/// Returns the bytes written, or 0 if `out` is too small.
std::size_t SerializeFields(const MessageDesc& m, const void* msg_bytes, std::span<std::uint8_t> out);
/// Reads `in` into the struct at `msg_bytes`; on failure the struct is left unchanged.
DeserializeStatus DeserializeFields(const MessageDesc& m, std::span<const std::uint8_t> in,
                                    void* msg_bytes, std::size_t* bad_field = nullptr);

template <class Msg>
std::size_t Serialize(const Msg& msg, std::span<std::uint8_t> out) {
  static_assert(std::is_trivially_copyable_v<Msg> && std::is_standard_layout_v<Msg>);
  return SerializeFields(DescOf<Msg>(), &msg, out);
}
template <class Msg>
DeserializeStatus Deserialize(std::span<const std::uint8_t> in, Msg& msg,
                              std::size_t* bad_field = nullptr) {
  static_assert(std::is_trivially_copyable_v<Msg> && std::is_standard_layout_v<Msg>);
  return DeserializeFields(DescOf<Msg>(), in, &msg, bad_field);
}

}  // namespace fsvf::link
