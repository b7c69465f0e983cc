#include "link/realtime_health.hpp"

#include <fmt/format.h>

namespace fsvf::link {

namespace {
double Ms(TimeNs ns) { return NsToSeconds(ns) * 1e3; }
}  // namespace

std::optional<Invalidity> JudgeRealtimeHealth(const HealthObservation& o, const ValidityLimits& limits) {
  using run::InvalidKind;
  if (o.max_wakeup_late_ns > limits.max_stall_ns) {
    // This process did not run (SIGSTOP, host overload): its own fault, whatever the peer did.
    const std::string at = o.max_late_step ? fmt::format(" at step {}", *o.max_late_step) : "";
    return Invalidity{InvalidKind::kStalled, fmt::format("stalled: {} woke {:.0f} ms late{} (limit {:.0f} ms)",
                                                         o.loop_name, Ms(o.max_wakeup_late_ns), at,
                                                         Ms(limits.max_stall_ns))};
  }
  switch (o.peer) {
    case PeerEnd::kNone: break;
    case PeerEnd::kLost: return Invalidity{InvalidKind::kPeerLost, "link: peer lost"};
    case PeerEnd::kClosed: return Invalidity{InvalidKind::kPeerClosed, "link: peer_closed"};
    case PeerEnd::kError: return Invalidity{InvalidKind::kLinkError, "link: error"};
  }
  if (o.commands != nullptr) {
    const CommandAgeTracker& c = *o.commands;
    if (c.Exceeded()) {
      return Invalidity{InvalidKind::kCommandAge,
                        fmt::format("command age {} periods at step {} (limit {}): no fresh command from "
                                    "flight_sw in time",
                                    c.AgePeriods(), o.step, limits.max_command_age_periods)};
    }
    if (o.since_fresh_command_ns && *o.since_fresh_command_ns > o.peer_timeout_ns) {
      return Invalidity{InvalidKind::kNoCommand,
                        fmt::format("link: no command for {:.3g} s", NsToSeconds(*o.since_fresh_command_ns))};
    }
    const CommandAgeStats& s = c.Stats();
    if (static_cast<double>(s.held_old_max_in_window) > limits.max_held_in_window * kHeldWindowPeriods) {
      return Invalidity{InvalidKind::kCommandsHeld,
                        fmt::format("commands held: {} of {} periods flown on a command older than {} periods "
                                    "(limit {:.0f} %)",
                                    s.held_old_max_in_window, kHeldWindowPeriods, kHeldAgePeriods,
                                    limits.max_held_in_window * 100.0)};
    }
    const std::optional<double> held = s.HeldOldFraction();
    if (o.whole_run && held && s.periods >= limits.min_periods_for_held && *held > limits.max_held_fraction) {
      return Invalidity{InvalidKind::kCommandsHeld,
                        fmt::format("commands held: {:.1f} % of the periods flown on a command older than {} "
                                    "periods ({} of {}; limit {:.1f} %)",
                                    *held * 100.0, kHeldAgePeriods, s.held_old, s.periods,
                                    limits.max_held_fraction * 100.0)};
    }
  }
  if (o.whole_run) {
    const std::optional<double> loss = FrameLossFraction(o.frames_received, o.frames_lost, limits);
    if (loss && *loss > limits.max_frame_loss_fraction) {
      return Invalidity{InvalidKind::kFrameLoss,
                        fmt::format("link: {:.1f} % of the {} lost (limit {:.1f} %)", *loss * 100.0,
                                    o.inbound_name, limits.max_frame_loss_fraction * 100.0)};
    }
  }
  return std::nullopt;
}

}  // namespace fsvf::link
