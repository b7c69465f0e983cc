#pragma once
// The link as the two executables see it: typed Send, Poll with a timeout, handshake, statistics.
//
//   LinkEndpoint ep = LinkEndpoint::Open("udp://127.0.0.1:47000", {.role = Role::kVehicleSim});
//   HandshakeOutcome h = ep.Handshake(hs_params);           // start-up: refuses on schema mismatch
//   ep.Send(sensor_frame);                                  // never blocks
//   PollResult r = ep.Poll(2 * kNsPerMs);                   // kMessage / kTimeout / kPeerLost / ...
//   if (auto* cmd = std::get_if<msg::ActuatorCommand>(&r.message)) { ... }
// Cyclic path: statuses and counters only, never exceptions. Open() throws ConfigError (bad spec,
// port, device). Peer Handshakes arriving after agreement are answered here, never surfaced.
// One thread owns an endpoint (the G&C task or the simulator loop): it is not thread-safe.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/msg/messages.hpp"
#include "common/time/time.hpp"
#include "link/frame_codec.hpp"
#include "link/handshake.hpp"
#include "link/link_monitor.hpp"
#include "link/message_codec.hpp"
#include "link/link_recording.hpp"
#include "link/transport.hpp"

namespace fsvf::link {

struct EndpointParams {
  Role role = Role::kVehicleSim;
  TimeNs peer_timeout_ns = 500 * kNsPerMs;  ///< no valid frame for this long: peer lost
  std::size_t queue_capacity = 4096;         ///< outbound queue of stream transports [bytes]
  /// Most bytes one Poll reads once its timeout has passed (a flood of garbage must not keep the
  /// caller in Poll forever; what is left stays in the OS for the next period).
  std::size_t drain_budget_bytes = std::size_t{64} * 1024;
};

enum class PollStatus : std::uint8_t {
  kMessage,     ///< `message` holds a valid message
  kTimeout,     ///< nothing valid within the timeout
  kPeerLost,    ///< no valid frame for longer than peer_timeout_ns (reported when it happens, and
                ///< at the end of every Poll that got nothing while the peer stays lost)
  kPeerClosed,  ///< the transport reports the other end closed (pty EIO/EOF)
  kError,       ///< OS error on the transport (counted)
};
[[nodiscard]] const char* PollStatusName(PollStatus s);

struct PollResult {
  PollStatus status = PollStatus::kTimeout;
  AnyMessage message;  ///< valid iff status == kMessage
};

/// Latest wins: what one DrainLatest found.
struct DrainResult {
  /// kMessage: at least one valid message was taken; otherwise what ended the drain (kTimeout: the
  /// transport is empty; kPeerLost, kPeerClosed, kError as in Poll). Messages found before a
  /// kPeerClosed/kError are still returned (status is then the fault).
  PollStatus status = PollStatus::kTimeout;
  std::optional<msg::SensorFrame> frame;        ///< the newest SensorFrame of this drain
  std::optional<msg::ActuatorCommand> command;  ///< the newest ActuatorCommand of this drain
  std::uint32_t superseded = 0;                 ///< valid messages replaced by a newer one here
};

struct HandshakeOutcome {
  HandshakeState state = HandshakeState::kWaiting;
  std::string reason;  ///< which message or setting differs (refused), or why it timed out
  msg::Handshake peer{};
  [[nodiscard]] bool Ok() const { return state == HandshakeState::kAgreed; }
};

/// Everything the logs and the soak report need, in one flat struct.
struct LinkStats {
  std::uint64_t frames_in = 0;          ///< valid messages received (handshakes included)
  std::uint64_t frames_out = 0;         ///< Send calls handed to the OS or queued
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t bad_version = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t bad_value = 0;          ///< valid CRC, an enum/flag out of range
  std::uint64_t resyncs = 0;
  std::uint64_t bytes_discarded = 0;
  std::uint64_t sequence_gaps = 0;
  std::uint64_t frames_lost = 0;        ///< inferred from sequence numbers
  std::uint64_t sequence_resets = 0;
  std::uint64_t frames_dropped_out = 0; ///< outbound frames dropped (queue or socket buffer full)
  std::uint64_t write_errors = 0;
  std::uint64_t read_errors = 0;
  std::uint64_t foreign_datagrams = 0;
  std::uint64_t frames_superseded = 0;  ///< valid messages skipped by DrainLatest (a newer one won)
  std::uint64_t drain_budget_hits = 0;  ///< Polls that stopped at drain_budget_bytes with input left
  std::uint64_t peer_loss_events = 0;
  std::uint64_t peer_closed_events = 0;
  TimeNs max_interarrival_ns = 0;       ///< between valid frames
  std::size_t max_queued_bytes = 0;
};

class LinkEndpoint {
 public:
  LinkEndpoint(std::unique_ptr<Transport> transport, const EndpointParams& params);
  /// Parses and opens a link spec (see link_spec.hpp). Throws ConfigError.
  static LinkEndpoint Open(const std::string& spec, const EndpointParams& params);

  /// Frames and writes one message; never blocks (see WriteStatus for drops).
  WriteStatus Send(const msg::SensorFrame& m);
  WriteStatus Send(const msg::ActuatorCommand& m);
  WriteStatus Send(const msg::Handshake& m);

  /// Next valid message, waiting at most `timeout_ns` (0: only what is already there).
  PollResult Poll(TimeNs timeout_ns);

  /// Latest wins, once per period: reads everything the transport holds now (never waits; at most
  /// drain_budget_bytes), keeps the newest SensorFrame and the newest ActuatorCommand and counts the
  /// ones they superseded. Handshakes are answered as in Poll.
  DrainResult DrainLatest();

  /// Records every chunk of received bytes with its time (see link_recording.hpp); nullptr: off.
  /// The recorder must outlive the endpoint's use.
  void SetRecorder(LinkRecordWriter* recorder) { recorder_ = recorder; }

  /// Start-up handshake (blocking up to params.timeout_ns). Bytes that arrive right after the
  /// agreement stay buffered for the next Poll; other messages before it are dropped.
  HandshakeOutcome Handshake(const HandshakeParams& params);
  /// As above with an explicit local Handshake (tests of mismatches).
  HandshakeOutcome Handshake(const HandshakeParams& params, const msg::Handshake& local);

  [[nodiscard]] LinkStats Stats() const;
  [[nodiscard]] PeerState Peer() const { return monitor_.State(); }
  [[nodiscard]] const std::string& PtySlavePath() const { return pty_slave_path_; }
  [[nodiscard]] std::string Describe() const { return transport_->Describe(); }
  [[nodiscard]] Transport& GetTransport() { return *transport_; }

 private:
  template <class Msg>
  WriteStatus SendAny(const Msg& m);

  std::unique_ptr<Transport> transport_;
  EndpointParams params_;
  std::unique_ptr<FrameDecoder> decoder_;  // 1 kB of buffers: on the heap once, not per call
  LinkMonitor monitor_;
  std::array<std::uint8_t, kMaxFrameSize> tx_{};
  std::array<std::uint8_t, 2048> rx_{};
  std::size_t rx_pos_ = 0;
  std::size_t rx_len_ = 0;
  std::uint16_t seq_ = 0;
  std::uint64_t frames_in_ = 0;
  std::uint64_t frames_out_ = 0;
  std::uint64_t bad_value_ = 0;
  std::uint64_t peer_closed_events_ = 0;
  std::uint64_t superseded_ = 0;
  std::uint64_t drain_budget_hits_ = 0;
  LinkRecordWriter* recorder_ = nullptr;
  bool agreed_ = false;
  msg::Handshake local_hs_{};
  std::string pty_slave_path_;
};

}  // namespace fsvf::link
