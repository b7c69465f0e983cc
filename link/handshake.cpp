#include "link/handshake.hpp"

#include <random>

#include <fmt/format.h>

#include "link/schema.hpp"

namespace fsvf::link {

const char* RoleName(Role r) {
  switch (r) {
    case Role::kVehicleSim: return "vehicle_sim";
    case Role::kFlightSw: return "flight_sw";
  }
  return "?";
}

const char* RunModeName(RunMode m) {
  switch (m) {
    case RunMode::kLockstep: return "lockstep";
    case RunMode::kRealtime: return "realtime";
  }
  return "?";
}

msg::Handshake MakeHandshake(const HandshakeParams& p, TimeNs t_ns) {
  msg::Handshake h;
  h.t_ns = t_ns;
  h.schema_hash = SchemaHash();
  h.sensor_frame_hash = MessageHash(DescOf<msg::SensorFrame>());
  h.actuator_command_hash = MessageHash(DescOf<msg::ActuatorCommand>());
  h.role = static_cast<std::uint8_t>(p.role);
  h.mode = static_cast<std::uint8_t>(p.mode);
  h.period_ns = p.period_ns;
  h.session_id = p.session_id;
  return h;
}

std::uint32_t DrawSessionId() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = rd();
  return id;
}

std::string RunId(const msg::Handshake& local, const msg::Handshake& peer) {
  const msg::Handshake* vs = nullptr;
  const msg::Handshake* fsw = nullptr;
  for (const msg::Handshake* h : {&local, &peer}) {
    if (h->role == static_cast<std::uint8_t>(Role::kVehicleSim)) vs = h;
    if (h->role == static_cast<std::uint8_t>(Role::kFlightSw)) fsw = h;
  }
  if (vs == nullptr || fsw == nullptr || vs->session_id == 0 || fsw->session_id == 0) return {};
  return fmt::format("{:08x}-{:08x}", vs->session_id, fsw->session_id);
}

std::string CompareHandshakes(const msg::Handshake& local, const msg::Handshake& peer) {
  std::string r;
  auto add = [&r](const std::string& s) {
    if (!r.empty()) r += "; ";
    r += s;
  };
  if (local.sensor_frame_hash != peer.sensor_frame_hash) {
    add(fmt::format("SensorFrame layout differs (local hash {:#010x}, peer {:#010x})",
                    local.sensor_frame_hash, peer.sensor_frame_hash));
  }
  if (local.actuator_command_hash != peer.actuator_command_hash) {
    add(fmt::format("ActuatorCommand layout differs (local hash {:#010x}, peer {:#010x})",
                    local.actuator_command_hash, peer.actuator_command_hash));
  }
  if (local.schema_hash != peer.schema_hash && r.empty()) {
    add(fmt::format("Handshake layout or frame version differs (schema hash local {:#010x}, peer {:#010x})",
                    local.schema_hash, peer.schema_hash));
  }
  if (local.role == peer.role) {
    add(fmt::format("peer has the same role ({})", RoleName(static_cast<Role>(local.role))));
  }
  if (local.mode != peer.mode) {
    add(fmt::format("run mode differs (local {}, peer {})", RunModeName(static_cast<RunMode>(local.mode)),
                    RunModeName(static_cast<RunMode>(peer.mode))));
  }
  if (local.period_ns != peer.period_ns) {
    add(fmt::format("G&C period differs (local {} ns, peer {} ns)", local.period_ns, peer.period_ns));
  }
  return r;
}

HandshakeMachine::HandshakeMachine(const HandshakeParams& params, const msg::Handshake& local)
    : params_(params), local_(local) {}

bool HandshakeMachine::Step(TimeNs now_ns, msg::Handshake& out) {
  if (!started_) {
    started_ = true;
    start_ns_ = now_ns;
    last_sent_ns_ = now_ns;
    out = local_;
    out.t_ns = now_ns;
    out.reserved[0] = 0;
    return true;
  }
  bool send = false;
  if (state_ == HandshakeState::kWaiting) {
    if (now_ns - start_ns_ >= params_.timeout_ns) {
      state_ = HandshakeState::kTimedOut;
      reason_ = fmt::format("no handshake from the peer within {:.3f} s", NsToSeconds(params_.timeout_ns));
      return false;
    }
    send = now_ns - last_sent_ns_ >= params_.resend_interval_ns;
  } else if (reply_pending_) {
    send = true;  // agreed or refused: the peer still needs ours to reach its own verdict
  }
  if (!send) return false;
  reply_pending_ = false;
  last_sent_ns_ = now_ns;
  out = local_;
  out.t_ns = now_ns;
  out.reserved[0] = state_ == HandshakeState::kWaiting ? 0 : 1;
  return true;
}

void HandshakeMachine::OnPeer(const msg::Handshake& peer, TimeNs /*now_ns*/) {
  // Answer only a peer that has not got ours yet (ack 0): two agreed sides must not ping-pong.
  if (peer.reserved[0] == 0) reply_pending_ = true;
  if (state_ != HandshakeState::kWaiting) return;
  peer_ = peer;
  reason_ = CompareHandshakes(local_, peer);
  state_ = reason_.empty() ? HandshakeState::kAgreed : HandshakeState::kRefused;
}

}  // namespace fsvf::link
