#pragma once
// Peer liveness from VALID frames only (a dead UDP peer says nothing, garbage must not keep a link
// "alive"), plus inter-arrival statistics. Pure: time is an input.
#include <cstdint>

#include "common/time/time.hpp"

namespace fsvf::link {

enum class PeerState : std::uint8_t {
  kNotYetSeen,  ///< no valid frame yet (start-up: the handshake has its own timeout)
  kAlive,
  kLost,        ///< no valid frame for longer than the timeout
};

[[nodiscard]] const char* PeerStateName(PeerState s);

class LinkMonitor {
 public:
  explicit LinkMonitor(TimeNs timeout_ns) : timeout_ns_(timeout_ns) {}

  void OnValidFrame(TimeNs now_ns);
  /// Updates and returns the state; each transition to kLost counts one loss event.
  PeerState Check(TimeNs now_ns);

  [[nodiscard]] PeerState State() const { return state_; }
  [[nodiscard]] TimeNs TimeoutNs() const { return timeout_ns_; }
  [[nodiscard]] TimeNs LastValidNs() const { return last_valid_ns_; }
  [[nodiscard]] TimeNs MaxInterarrivalNs() const { return max_interarrival_ns_; }
  [[nodiscard]] std::uint64_t LossEvents() const { return loss_events_; }

 private:
  TimeNs timeout_ns_;
  PeerState state_ = PeerState::kNotYetSeen;
  TimeNs last_valid_ns_ = 0;
  TimeNs max_interarrival_ns_ = 0;
  std::uint64_t loss_events_ = 0;
};

}  // namespace fsvf::link
