#pragma once
// Why a run is invalid: the facility failed, so the flight says nothing about the flight software.
// One enum, one name table (summary.json `invalid_kind`); the sentence beside it (`invalid_reason`)
// is for people and is never parsed.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace fsvf::run {

enum class InvalidKind : std::uint8_t {
  kHandshake,       ///< the link never agreed (timeout) at start-up
  kStalled,         ///< the process's own loop woke later than the stall limit
  kPeerLost,        ///< no valid message from the peer for its timeout
  kPeerClosed,      ///< the transport reported the other end closed
  kLinkError,       ///< an OS error on the transport
  kNoCommand,       ///< the simulator got no command in time (lockstep: for the step it waits on)
  kCommandAge,      ///< the command in effect grew older than the command-age limit
  kCommandsHeld,    ///< too many periods flown on an old (held) command
  kFrameLoss,       ///< too many frames lost on the way (sequence numbers)
  kNoRecord,        ///< a process ended without writing its half of the record (killed, crashed)
  kModeMismatch,    ///< the two processes ran in different modes
  kStreamMismatch,  ///< lockstep: the simulator applied another command stream than flight_sw sent
};
inline constexpr InvalidKind kAllInvalidKinds[] = {
    InvalidKind::kHandshake,  InvalidKind::kStalled,      InvalidKind::kPeerLost,  InvalidKind::kPeerClosed,
    InvalidKind::kLinkError,  InvalidKind::kNoCommand,    InvalidKind::kCommandAge, InvalidKind::kCommandsHeld,
    InvalidKind::kFrameLoss,  InvalidKind::kNoRecord,     InvalidKind::kModeMismatch,
    InvalidKind::kStreamMismatch};

/// The name in summary.json and reports ("stalled", "commands_held", ...).
[[nodiscard]] constexpr std::string_view InvalidKindName(InvalidKind k) {
  switch (k) {
    case InvalidKind::kHandshake: return "handshake";
    case InvalidKind::kStalled: return "stalled";
    case InvalidKind::kPeerLost: return "peer_lost";
    case InvalidKind::kPeerClosed: return "peer_closed";
    case InvalidKind::kLinkError: return "link_error";
    case InvalidKind::kNoCommand: return "no_command";
    case InvalidKind::kCommandAge: return "command_age";
    case InvalidKind::kCommandsHeld: return "commands_held";
    case InvalidKind::kFrameLoss: return "frame_loss";
    case InvalidKind::kNoRecord: return "no_record";
    case InvalidKind::kModeMismatch: return "mode_mismatch";
    case InvalidKind::kStreamMismatch: return "stream_mismatch";
  }
  return "?";
}

[[nodiscard]] constexpr std::optional<InvalidKind> InvalidKindFromName(std::string_view name) {
  for (const InvalidKind k : kAllInvalidKinds) {
    if (InvalidKindName(k) == name) return k;
  }
  return std::nullopt;
}

}  // namespace fsvf::run

namespace fsvf::run {
// The table lists every kind in order, and there is no kind past its end (a new enumerator must be
// named in InvalidKindName, -Wswitch, and then fails here until it is in the table).
constexpr bool InvalidKindTableComplete() {
  std::size_t i = 0;
  for (const InvalidKind k : kAllInvalidKinds) {
    if (static_cast<std::size_t>(k) != i++) return false;
  }
  return InvalidKindName(static_cast<InvalidKind>(i)) == "?";
}
static_assert(InvalidKindTableComplete(), "kAllInvalidKinds must list every InvalidKind in order");
}  // namespace fsvf::run
