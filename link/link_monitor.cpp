#include "link/link_monitor.hpp"

#include <algorithm>

namespace fsvf::link {

const char* PeerStateName(PeerState s) {
  switch (s) {
    case PeerState::kNotYetSeen: return "not_yet_seen";
    case PeerState::kAlive: return "alive";
    case PeerState::kLost: return "lost";
  }
  return "?";
}

void LinkMonitor::OnValidFrame(TimeNs now_ns) {
  if (state_ != PeerState::kNotYetSeen) {
    max_interarrival_ns_ = std::max(max_interarrival_ns_, now_ns - last_valid_ns_);
  }
  last_valid_ns_ = now_ns;
  state_ = PeerState::kAlive;
}

PeerState LinkMonitor::Check(TimeNs now_ns) {
  if (state_ == PeerState::kAlive && now_ns - last_valid_ns_ > timeout_ns_) {
    state_ = PeerState::kLost;
    ++loss_events_;
  }
  return state_;
}

}  // namespace fsvf::link
