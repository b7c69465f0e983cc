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
#include <climits>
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
#include "link/realtime_health.hpp"
#include "link/sequence_tracker.hpp"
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

/// After the agreement a peer's Handshake that says it has not got ours is answered at most this often.
inline constexpr TimeNs kHandshakeReplyIntervalNs = 100 * kNsPerMs;

enum class PollStatus : std::uint8_t {
  kMessage,     ///< `message` holds a valid message
  kTimeout,     ///< nothing valid within the timeout
  kPeerLost,    ///< no valid frame for longer than peer_timeout_ns (reported when it happens, and
                ///< at the end of every Poll that got nothing while the peer stays lost)
  kPeerClosed,  ///< the transport reports the other end closed (pty EIO/EOF)
  kError,       ///< OS error on the transport (counted)
};
[[nodiscard]] const char* PollStatusName(PollStatus s);
/// The invalid-run kind and sentence of a poll status that ends a run (kPeerLost, kPeerClosed,
/// kError; anything else reads as a link error).
[[nodiscard]] Invalidity LinkEndInvalidity(PollStatus s);

struct PollResult {
  PollStatus status = PollStatus::kTimeout;
  AnyMessage message;  ///< valid iff status == kMessage
};

/// Latest wins: what one DrainLatest found. "Newest" is by step (the period a message belongs to),
/// not by arrival: a message that arrives after one of a later step (a replay, a reordered datagram)
/// never replaces it.
struct DrainResult {
  /// kMessage: at least one valid message was taken; otherwise what ended the drain (kTimeout: the
  /// transport is empty; kPeerLost, kPeerClosed, kError as in Poll). Messages found before a
  /// kPeerClosed/kError are still returned (status is then the fault).
  PollStatus status = PollStatus::kTimeout;
  std::optional<msg::SensorFrame> frame;        ///< the SensorFrame of the highest step (<= max_step)
  std::optional<msg::ActuatorCommand> command;  ///< the ActuatorCommand of the highest step (<= max_step)
  /// The highest step of an end_of_run SensorFrame (<= max_step) in this drain, even when a frame of
  /// a higher step came too: the end of the run is never lost behind another frame.
  std::optional<std::uint32_t> end_of_run_step;
  std::uint32_t superseded = 0;    ///< valid messages replaced by one of a higher step here
  std::uint32_t out_of_order = 0;  ///< valid messages of a lower step than one already taken here
  std::uint32_t beyond_step = 0;   ///< valid messages of a step above max_step: not taken
};

struct HandshakeOutcome {
  HandshakeState state = HandshakeState::kWaiting;
  std::string reason;  ///< which message or setting differs (refused), or why it timed out
  msg::Handshake peer{};
  std::string run_id;  ///< agreed only: link::RunId of ours and the peer's (summary.json run_id)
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
  std::uint64_t sequence_gaps = 0;      ///< forward sequence steps by more than one
  std::uint64_t frames_lost = 0;        ///< never arrived (sequence numbers; late arrivals do not count)
  std::uint64_t sequence_resets = 0;    ///< the sequence count started again (two frames after a jump)
  std::uint64_t frames_received = 0;    ///< distinct sequence numbers that arrived (loss denominator)
  std::uint64_t frames_late = 0;        ///< arrived behind a newer frame (reordered on the way): delivered
  std::uint64_t frames_duplicate = 0;   ///< a sequence number seen before (replayed, duplicated): dropped
  std::uint64_t frames_implausible = 0; ///< a sequence jump beyond the window (forged, stale): dropped
  std::uint64_t drain_out_of_order = 0; ///< DrainLatest: a lower step than one already taken (not kept)
  std::uint64_t drain_beyond_step = 0;  ///< DrainLatest: a step above the caller's bound (not kept)
  std::uint64_t handshake_replies = 0;  ///< answers to the peer's Handshakes after the agreement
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
  /// drain_budget_bytes), keeps the SensorFrame and the ActuatorCommand of the highest step not above
  /// `max_step` (a message of a later step than the caller can have asked for is not genuine) and
  /// counts the others. Handshakes are answered as in Poll.
  DrainResult DrainLatest(std::uint32_t max_step = UINT32_MAX);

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
  SequenceTracker sequence_;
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
  std::uint64_t drain_out_of_order_ = 0;
  std::uint64_t drain_beyond_step_ = 0;
  std::uint64_t handshake_replies_ = 0;
  TimeNs last_handshake_reply_ns_ = 0;
  LinkRecordWriter* recorder_ = nullptr;
  bool agreed_ = false;
  msg::Handshake local_hs_{};
  std::string pty_slave_path_;
};

}  // namespace fsvf::link
