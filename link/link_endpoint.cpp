#include "link/link_endpoint.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "common/time/monotonic_clock.hpp"
#include "link/link_spec.hpp"

namespace fsvf::link {

const char* PollStatusName(PollStatus s) {
  switch (s) {
    case PollStatus::kMessage: return "message";
    case PollStatus::kTimeout: return "timeout";
    case PollStatus::kPeerLost: return "peer_lost";
    case PollStatus::kPeerClosed: return "peer_closed";
    case PollStatus::kError: return "error";
  }
  return "?";
}

Invalidity LinkEndInvalidity(PollStatus s) {
  const run::InvalidKind kind = s == PollStatus::kPeerLost     ? run::InvalidKind::kPeerLost
                                : s == PollStatus::kPeerClosed ? run::InvalidKind::kPeerClosed
                                                               : run::InvalidKind::kLinkError;
  return Invalidity{kind, std::string("link: ") + PollStatusName(s)};
}

LinkEndpoint::LinkEndpoint(std::unique_ptr<Transport> transport, const EndpointParams& params)
    : transport_(std::move(transport)),
      params_(params),
      decoder_(std::make_unique<FrameDecoder>(MessageIdTable())),
      monitor_(params.peer_timeout_ns) {}

LinkEndpoint LinkEndpoint::Open(const std::string& spec, const EndpointParams& params) {
  const LinkSpec s = ParseLinkSpec(spec, params.role);
  std::string slave;
  LinkEndpoint ep(OpenTransport(s, &slave, params.queue_capacity), params);
  ep.pty_slave_path_ = slave;
  return ep;
}

template <class Msg>
WriteStatus LinkEndpoint::SendAny(const Msg& m) {
  const std::size_t n = EncodeMessage(m, seq_, tx_);
  ++seq_;  // also on a drop: the peer then sees the gap
  const WriteStatus st = transport_->Write({tx_.data(), n});
  if (st == WriteStatus::kSent || st == WriteStatus::kQueued) ++frames_out_;
  return st;
}

WriteStatus LinkEndpoint::Send(const msg::SensorFrame& m) { return SendAny(m); }
WriteStatus LinkEndpoint::Send(const msg::ActuatorCommand& m) { return SendAny(m); }
WriteStatus LinkEndpoint::Send(const msg::Handshake& m) { return SendAny(m); }

PollResult LinkEndpoint::Poll(TimeNs timeout_ns) {
  PollResult r;
  const TimeNs deadline = MonotonicNowNs() + std::max<TimeNs>(timeout_ns, 0);
  bool looked = false;            // at least one read since the deadline passed came back empty
  std::size_t read_bytes = 0;     // read in this call (bounded once the deadline has passed)
  for (;;) {
    // 1. Everything already buffered.
    Frame f;
    DecodeStatus ds = DecodeStatus::kNeedMore;
    while ((ds = decoder_->Next(f)) != DecodeStatus::kNeedMore) {
      if (ds != DecodeStatus::kFrame) continue;  // counted by the decoder
      AnyMessage m;
      if (DecodeMessage(f, m) != MessageStatus::kOk) {
        ++bad_value_;  // before the sequence is looked at: a rejected frame says nothing of it
        continue;
      }
      if (!Delivered(sequence_.OnFrame(f.seq))) continue;  // a duplicate or an implausible jump
      monitor_.OnValidFrame(MonotonicNowNs());
      ++frames_in_;
      if (agreed_) {
        if (const auto* hs = std::get_if<msg::Handshake>(&m)) {
          // The peer has not got ours yet: answer, at most once per kHandshakeReplyInterval (a flood
          // of Handshakes must not make this endpoint send as many).
          const TimeNs now = MonotonicNowNs();
          if (hs->reserved[0] == 0 &&
              (handshake_replies_ == 0 || now - last_handshake_reply_ns_ >= kHandshakeReplyIntervalNs)) {
            msg::Handshake h = local_hs_;
            h.t_ns = now;
            h.reserved[0] = 1;
            Send(h);
            ++handshake_replies_;
            last_handshake_reply_ns_ = now;
          }
          continue;
        }
      }
      r.status = PollStatus::kMessage;
      r.message = m;
      return r;
    }
    // 2. Bytes read earlier that did not fit the decoder yet.
    if (rx_pos_ < rx_len_) {
      rx_pos_ += decoder_->Feed({rx_.data() + rx_pos_, rx_len_ - rx_pos_});
      continue;
    }
    const TimeNs now = MonotonicNowNs();
    const PeerState before = monitor_.State();
    const PeerState ps = monitor_.Check(now);
    if (ps == PeerState::kLost && before == PeerState::kAlive) {
      sequence_.Reset();  // a peer that comes back may have restarted: its numbers start anew
      r.status = PollStatus::kPeerLost;  // the transition, reported once at the moment it happens
      return r;
    }
    const TimeNs left = deadline - now;
    if (left <= 0 && read_bytes >= params_.drain_budget_bytes) {
      ++drain_budget_hits_;  // a flood: leave the rest in the OS, the caller's period goes on
      looked = true;
    }
    if (left <= 0 && looked) {
      r.status = ps == PeerState::kLost ? PollStatus::kPeerLost : PollStatus::kTimeout;
      return r;
    }
    // 3. Read (with the remaining time). Once the time is up, keep reading without waiting until the
    //    transport is empty: returning after one chunk of garbage would leave valid frames queued
    //    behind it and every later period would act on older ones (commands 1.5 s old were seen).
    //    While the peer is alive, wake up when its valid-frame deadline passes (loss on time).
    TimeNs wait = std::max<TimeNs>(left, 0);
    if (ps == PeerState::kAlive) {
      wait = std::min(wait, std::max<TimeNs>(monitor_.LastValidNs() + monitor_.TimeoutNs() - now + 1, 0));
    }
    const ReadResult rr = transport_->Read(rx_, wait);
    switch (rr.status) {
      case IoStatus::kOk:
        rx_pos_ = 0;
        rx_len_ = rr.bytes;
        read_bytes += rr.bytes;
        if (recorder_ != nullptr) recorder_->Append(MonotonicNowNs(), {rx_.data(), rr.bytes});
        break;
      case IoStatus::kTimeout:
        if (MonotonicNowNs() >= deadline) looked = true;
        break;
      case IoStatus::kPeerClosed:
        ++peer_closed_events_;
        r.status = PollStatus::kPeerClosed;
        return r;
      case IoStatus::kError:
        r.status = PollStatus::kError;
        return r;
    }
  }
}

namespace {
/// Keeps `m` in `slot` if its step is the highest so far (not above max_step); counts the others.
template <class Msg>
void KeepNewest(std::optional<Msg>& slot, const Msg& m, std::uint32_t max_step, DrainResult& d) {
  if (m.step > max_step) {
    ++d.beyond_step;
  } else if (!slot) {
    slot = m;
  } else if (m.step > slot->step) {
    slot = m;
    ++d.superseded;
  } else {
    ++d.out_of_order;  // the same step again, or an older one: the kept one stays
  }
}
}  // namespace

DrainResult LinkEndpoint::DrainLatest(std::uint32_t max_step) {
  DrainResult d;
  const auto finish = [&](PollStatus status) {
    d.status = status;
    superseded_ += d.superseded;
    drain_out_of_order_ += d.out_of_order;
    drain_beyond_step_ += d.beyond_step;
    return d;
  };
  // Bounded like Poll: a peer sending valid messages faster than they are decoded cannot keep the
  // caller here (1024 messages is 100 s of frames at 10 ms).
  for (int n = 0;; ++n) {
    if (n == 1024) {
      ++drain_budget_hits_;
      return finish((d.frame || d.command) ? PollStatus::kMessage : PollStatus::kTimeout);
    }
    const PollResult r = Poll(0);
    if (r.status != PollStatus::kMessage) {
      const bool any = d.frame.has_value() || d.command.has_value();
      return finish((r.status == PollStatus::kTimeout && any) ? PollStatus::kMessage : r.status);
    }
    if (const auto* f = std::get_if<msg::SensorFrame>(&r.message)) {
      KeepNewest(d.frame, *f, max_step, d);
      if (f->end_of_run != 0 && f->step <= max_step && (!d.end_of_run_step || f->step > *d.end_of_run_step)) {
        d.end_of_run_step = f->step;
      }
    } else if (const auto* c = std::get_if<msg::ActuatorCommand>(&r.message)) {
      KeepNewest(d.command, *c, max_step, d);
    }
  }
}

HandshakeOutcome LinkEndpoint::Handshake(const HandshakeParams& params) {
  return Handshake(params, MakeHandshake(params, 0));
}

HandshakeOutcome LinkEndpoint::Handshake(const HandshakeParams& params, const msg::Handshake& local_in) {
  msg::Handshake local = local_in;
  if (local.session_id == 0) local.session_id = DrawSessionId();
  HandshakeMachine hm(params, local);
  local_hs_ = local;
  agreed_ = false;
  const TimeNs slice = std::max<TimeNs>(params.resend_interval_ns / 4, kNsPerMs);
  msg::Handshake out;
  while (!hm.Done()) {
    if (hm.Step(MonotonicNowNs(), out)) Send(out);
    if (hm.Done()) break;
    const PollResult r = Poll(slice);
    if (r.status == PollStatus::kMessage) {
      if (const auto* hs = std::get_if<msg::Handshake>(&r.message)) {
        hm.OnPeer(*hs, MonotonicNowNs());
      }  // anything else before the agreement is a leftover of an earlier run: dropped
    } else if (r.status == PollStatus::kPeerClosed) {
      // A pty whose peer has not opened (or reopened) the slave yet: wait, do not spin.
      std::this_thread::sleep_for(std::chrono::nanoseconds(slice));
    }
  }
  if (hm.Step(MonotonicNowNs(), out)) Send(out);  // the peer may still need ours to reach its verdict
  transport_->Flush();
  HandshakeOutcome o;
  o.state = hm.State();
  o.reason = hm.Reason();
  o.peer = hm.Peer();
  agreed_ = o.Ok();
  if (agreed_) o.run_id = RunId(local, o.peer);
  if (agreed_) sequence_.Reset();
  return o;
}

LinkStats LinkEndpoint::Stats() const {
  const DecoderCounters& d = decoder_->Counters();
  const TransportStats& t = transport_->Stats();
  LinkStats s;
  s.frames_in = frames_in_;
  s.frames_out = frames_out_;
  s.bytes_in = t.bytes_in;
  s.bytes_out = t.bytes_out;
  s.crc_errors = d.crc_failures;
  s.bad_length = d.bad_length;
  s.bad_version = d.bad_version;
  s.unknown_id = d.unknown_id;
  s.bad_value = bad_value_;
  s.resyncs = d.resyncs;
  s.bytes_discarded = d.bytes_discarded;
  const SequenceCounters& q = sequence_.Counters();
  s.sequence_gaps = q.gaps;
  s.frames_lost = q.Lost();
  s.sequence_resets = q.resets;
  s.frames_received = q.received;
  s.frames_late = q.late;
  s.frames_duplicate = q.duplicates;
  s.frames_implausible = q.implausible;
  s.drain_out_of_order = drain_out_of_order_;
  s.drain_beyond_step = drain_beyond_step_;
  s.handshake_replies = handshake_replies_;
  s.frames_dropped_out = t.frames_dropped;
  s.write_errors = t.write_errors;
  s.read_errors = t.read_errors;
  s.foreign_datagrams = t.foreign_datagrams;
  s.frames_superseded = superseded_;
  s.drain_budget_hits = drain_budget_hits_;
  s.peer_loss_events = monitor_.LossEvents();
  s.peer_closed_events = peer_closed_events_;
  s.max_interarrival_ns = monitor_.MaxInterarrivalNs();
  s.max_queued_bytes = t.max_queued_bytes;
  return s;
}

}  // namespace fsvf::link
