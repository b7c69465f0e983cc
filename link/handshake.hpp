#pragma once
// Link handshake as a pure state machine (time is an input; the endpoint adapts it to a transport).
//
// Both sides send their Handshake every resend interval until the peer's arrives, and answer every
// peer Handshake that does not yet acknowledge ours (so a side whose first Handshake was lost still
// completes). The acknowledgement travels in Handshake::reserved[0] (1 = "I have yours"), which keeps
// the layout of common/msg unchanged.
// The peer's schema hashes, role, mode and period are compared; on a mismatch the run is refused and
// Reason() says which message layout (or setting) differs.
#include <cstdint>
#include <string>

#include "common/msg/messages.hpp"
#include "common/time/time.hpp"

namespace fsvf::link {

enum class Role : std::uint8_t { kVehicleSim = 1, kFlightSw = 2 };
enum class RunMode : std::uint8_t { kLockstep = 1, kRealtime = 2 };

[[nodiscard]] const char* RoleName(Role r);
[[nodiscard]] const char* RunModeName(RunMode m);

struct HandshakeParams {
  Role role = Role::kVehicleSim;
  RunMode mode = RunMode::kLockstep;
  std::uint32_t period_ns = 10'000'000;
  std::uint32_t session_id = 0;  ///< this side's id of the run; 0: LinkEndpoint::Handshake draws one
  TimeNs resend_interval_ns = 100 * kNsPerMs;
  TimeNs timeout_ns = 10 * kNsPerSecond;  ///< give up if no peer Handshake by then
};

/// Our Handshake with the hashes of the compiled-in field tables.
[[nodiscard]] msg::Handshake MakeHandshake(const HandshakeParams& p, TimeNs t_ns);

enum class HandshakeState : std::uint8_t { kWaiting, kAgreed, kRefused, kTimedOut };

class HandshakeMachine {
 public:
  /// `local` is what we send (normally MakeHandshake; tests pass modified hashes).
  HandshakeMachine(const HandshakeParams& params, const msg::Handshake& local);
  explicit HandshakeMachine(const HandshakeParams& params)
      : HandshakeMachine(params, MakeHandshake(params, 0)) {}

  /// Call periodically. Returns true when `out` must be sent now.
  bool Step(TimeNs now_ns, msg::Handshake& out);
  /// A Handshake from the peer arrived.
  void OnPeer(const msg::Handshake& peer, TimeNs now_ns);

  [[nodiscard]] HandshakeState State() const { return state_; }
  [[nodiscard]] bool Done() const { return state_ != HandshakeState::kWaiting; }
  /// Why the handshake was refused or timed out (empty while waiting or agreed).
  [[nodiscard]] const std::string& Reason() const { return reason_; }
  [[nodiscard]] const msg::Handshake& Peer() const { return peer_; }

 private:
  HandshakeParams params_;
  msg::Handshake local_;
  msg::Handshake peer_{};
  HandshakeState state_ = HandshakeState::kWaiting;
  std::string reason_;
  bool started_ = false;
  bool reply_pending_ = false;
  TimeNs start_ns_ = 0;
  TimeNs last_sent_ns_ = 0;
};

/// A random session id, never 0 (the adapters' source of randomness: std::random_device).
[[nodiscard]] std::uint32_t DrawSessionId();

/// The run id of an agreed handshake: vehicle_sim's session id, '-', flight_sw's, 8 hex digits each,
/// so both sides derive the same text. Empty if a session id is 0 or the roles are not one of each.
[[nodiscard]] std::string RunId(const msg::Handshake& local, const msg::Handshake& peer);

/// Empty if `local` and `peer` are compatible, else every difference, one per "; ".
[[nodiscard]] std::string CompareHandshakes(const msg::Handshake& local, const msg::Handshake& peer);

}  // namespace fsvf::link
