#include "vehicle_sim/app/svf_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"
#include "common/msg/digest.hpp"
#include "vehicle_sim/sim_mission.hpp"
#include "common/time/monotonic_clock.hpp"
#include "link/link_endpoint.hpp"
#include "link/link_recording.hpp"
#include "link/realtime_health.hpp"
#include "link/link_stats_json.hpp"
#include "common/run/run_record.hpp"
#include "common/mat/log_mat.hpp"
#include "vehicle_sim/sim_run_outputs.hpp"
#include "vehicle_sim/run_end.hpp"
#include "vehicle_sim/sim_log.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::vsim {
namespace {

namespace fs = std::filesystem;

/// The simulator's release below the G&C task (SCHED_FIFO 80): above every SCHED_OTHER process, so a
/// build or a busy loop cannot delay the frame the G&C waits for (226 ms late measured at SCHED_OTHER).
constexpr int kSimLoopPriority = 70;

struct RealtimeSetup {
  bool fifo = false;
  bool memory_locked = false;
  std::vector<std::string> notes;
};

[[gnu::noinline]] unsigned PrefaultStack(std::size_t bytes) {
  constexpr std::size_t kChunk = std::size_t{16} * 1024;
  volatile unsigned char buf[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 4096) buf[i] = 0;
  const unsigned deeper = bytes > kChunk ? PrefaultStack(bytes - kChunk) : 0u;
  return deeper + buf[0];  // read after the recursion: the frame stays live (no tail call)
}

/// Real-time set-up of this (single-threaded) process: memory locked and the stack prefaulted, then
/// SCHED_FIFO for the loop. Each refusal degrades to the ordinary behaviour and is said in a note.
RealtimeSetup SetUpRealtime() {
  RealtimeSetup r;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.memory_locked = true;
    r.notes.push_back("mlockall: memory locked");
  } else {
    r.notes.push_back(fmt::format("mlockall not permitted ({}): pages may fault in the loop", std::strerror(errno)));
  }
  (void)PrefaultStack(std::size_t{256} * 1024);
  sched_param sp{};
  sp.sched_priority = kSimLoopPriority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc == 0) {
    r.fifo = true;
    r.notes.push_back(fmt::format("loop: SCHED_FIFO {}", kSimLoopPriority));
  } else {
    r.notes.push_back(fmt::format("SCHED_FIFO {} not permitted for the loop ({}): running SCHED_OTHER",
                                  kSimLoopPriority, std::strerror(rc)));
  }
  return r;
}

/// What the loop keeps across periods, and what the record reports of it.
struct LoopState {
  msg::ActuatorCommand cmd{};
  std::optional<link::Invalidity> invalid;
  std::uint64_t no_command = 0, resends = 0, slips = 0, stale_commands = 0;
  TimeNs max_lateness_ns = 0;
  std::uint32_t max_lateness_step = 0;
};

/// Lockstep: waits for the command answering `frame` (step k), re-sending the frame over a lossy
/// link every resend_ns. A command of another step is counted and ignored.
void AwaitLockstepCommand(link::LinkEndpoint& ep, const msg::SensorFrame& frame, TimeNs peer_timeout_ns,
                          LoopState& st) {
  const TimeNs resend_ns = 100 * kNsPerMs;
  TimeNs waited_ns = 0;
  for (;;) {
    const link::PollResult r = ep.Poll(resend_ns);
    if (r.status == link::PollStatus::kMessage) {
      if (const auto* c = std::get_if<msg::ActuatorCommand>(&r.message)) {
        if (c->step == frame.step) {
          st.cmd = *c;
          return;
        }
        ++st.stale_commands;
      }
      continue;
    }
    if (r.status == link::PollStatus::kTimeout) {
      waited_ns += resend_ns;
      if (waited_ns >= peer_timeout_ns) {
        st.invalid = link::Invalidity{run::InvalidKind::kNoCommand, "link: no command for step " + std::to_string(frame.step)};
        return;
      }
      (void)ep.Send(frame);
      ++st.resends;
      continue;
    }
    st.invalid = link::LinkEndInvalidity(r.status);
    return;
  }
}

/// Real time: the release of period k. Sleeps to its absolute time, drains the link (latest wins by
/// step, no command for a frame not sent yet), applies the newest command unless it is stale or not
/// newer than the one in effect, and judges the validity rules that end a run at once.
class RealtimeReleases {
 public:
  RealtimeReleases(TimeNs dt_ns, TimeNs peer_timeout_ns, const link::ValidityLimits& limits)
      : dt_ns_(dt_ns), peer_timeout_ns_(peer_timeout_ns), limits_(limits), ages_(limits),
        next_ns_(MonotonicNowNs()), last_fresh_ns_(next_ns_) {}

  void Release(link::LinkEndpoint& ep, std::uint32_t k, LoopState& st) {
    next_ns_ += dt_ns_;
    SleepUntilMonotonicNs(next_ns_);
    const TimeNs now = MonotonicNowNs();
    const TimeNs late = now - next_ns_;
    if (late > st.max_lateness_ns) {
      st.max_lateness_ns = late;
      st.max_lateness_step = k;
    }
    if (late > dt_ns_ && late <= limits_.max_stall_ns) {
      const TimeNs skipped = late / dt_ns_;
      st.slips += static_cast<std::uint64_t>(skipped);
      next_ns_ += skipped * dt_ns_;  // keep the grid; sim time still advances one period
    }
    const link::DrainResult d = ep.DrainLatest(k);  // a command answers a frame already sent
    if (d.status == link::PollStatus::kPeerClosed) peer_ = link::PeerEnd::kClosed;
    if (d.status == link::PollStatus::kError) peer_ = link::PeerEnd::kError;
    std::optional<std::uint32_t> fresh;
    if (d.command) fresh = d.command->step;
    const link::CommandDecision decision = ages_.OnRelease(k, fresh);
    if (decision == link::CommandDecision::kApply || decision == link::CommandDecision::kApplyLate) {
      st.cmd = *d.command;
      last_fresh_ns_ = now;
    } else {
      ++st.no_command;  // the last applied command is held (docs/svf.md)
    }
    st.invalid = JudgeRealtimeHealth(Observe(k, now, st, ep, false), limits_);
  }

  /// The whole-run rules (held fraction, commands lost) once the run is over.
  void Finish(const link::LinkEndpoint& ep, std::uint32_t k, LoopState& st) const {
    if (!st.invalid) st.invalid = JudgeRealtimeHealth(Observe(k, MonotonicNowNs(), st, ep, true), limits_);
  }

  [[nodiscard]] run::LinkHealth Health(const link::LinkStats& ls, const LoopState& st) const {
    const link::CommandAgeStats& a = ages_.Stats();
    run::LinkHealth h;
    h.commands_applied = a.applied;
    h.commands_late = a.late;
    h.commands_stale = a.stale;
    h.commands_old = a.old;
    h.periods_held = a.held;
    h.periods_held_old = a.held_old;
    h.periods_held_old_fraction = a.HeldOldFraction();
    h.periods_held_old_max_window = a.held_old_max_in_window;
    auto q = [&](double p) -> std::optional<double> {
      if (const auto v = a.Quantile(p)) return static_cast<double>(*v);
      return std::nullopt;
    };
    h.command_age_p50_periods = q(0.5);
    h.command_age_p99_periods = q(0.99);
    h.command_age_max_periods = q(1.0);
    if (a.applied > 0) h.command_in_effect_max_age_periods = static_cast<double>(a.max_age_periods);
    h.max_wakeup_lateness_ms = NsToSeconds(st.max_lateness_ns) * 1e3;
    h.frame_loss_fraction = link::FrameLossFraction(ls.frames_received, ls.frames_lost, limits_);
    h.frames_superseded = ls.frames_superseded;
    h.frames_late = ls.frames_late;
    h.frames_duplicate = ls.frames_duplicate;
    h.frames_implausible = ls.frames_implausible;
    return h;
  }

 private:
  [[nodiscard]] link::HealthObservation Observe(std::uint32_t k, TimeNs now, const LoopState& st,
                                                const link::LinkEndpoint& ep, bool whole_run) const {
    link::HealthObservation o;
    o.loop_name = "the simulator loop";
    o.inbound_name = "commands";
    o.max_wakeup_late_ns = st.max_lateness_ns;
    o.max_late_step = st.max_lateness_step;
    o.peer = peer_;
    o.since_fresh_command_ns = now - last_fresh_ns_;
    o.peer_timeout_ns = peer_timeout_ns_;
    o.commands = &ages_;
    o.step = k;
    if (whole_run) {
      const link::LinkStats ls = ep.Stats();
      o.frames_received = ls.frames_received;
      o.frames_lost = ls.frames_lost;
      o.whole_run = true;
    }
    return o;
  }

  TimeNs dt_ns_;
  TimeNs peer_timeout_ns_;
  link::ValidityLimits limits_;
  link::CommandAgeTracker ages_;
  TimeNs next_ns_;
  TimeNs last_fresh_ns_;
  link::PeerEnd peer_ = link::PeerEnd::kNone;
};

/// The link (and its recording, --record-link). false: a bad spec, port or file (said on stderr).
bool OpenLink(const SvfVehicleConfig& cfg, TimeNs peer_timeout_ns, std::optional<link::LinkEndpoint>& ep,
              std::unique_ptr<link::LinkRecordWriter>& recorder) {
  try {
    ep.emplace(link::LinkEndpoint::Open(
        cfg.link_spec, {.role = link::Role::kVehicleSim, .peer_timeout_ns = peer_timeout_ns}));
    if (!cfg.record_link_path.empty()) {
      recorder = std::make_unique<link::LinkRecordWriter>(cfg.record_link_path, 1);
      ep->SetRecorder(recorder.get());
    }
  } catch (const ConfigError& e) {
    std::cerr << "vehicle_sim: " << e.what() << '\n';
    return false;
  }
  return true;
}

/// Tells the flight software the run is over (several times: UDP may drop one). The frame's step
/// follows every frame sent (`next_step`), so flight_sw can tell it from another run's end_of_run.
void SendEndOfRun(link::LinkEndpoint& ep, VehicleSimulator& sim, std::uint32_t next_step) {
  msg::SensorFrame end = sim.Sense();
  end.end_of_run = 1;
  end.step = next_step;
  for (int i = 0; i < 3; ++i) (void)ep.Send(end);
}

/// The simulator's half of the record, before the run.
run::RunRecord NewSimRecord(const SvfVehicleConfig& cfg, const LoadedMission& mission, const link::LinkEndpoint& ep) {
  run::RunRecord record;
  record.kind = cfg.realtime ? run::RunKind::kSvfRealtime : run::RunKind::kSvfLockstep;
  record.producer = "vehicle_sim";
  record.mission = mission.mission.header.name;
  record.expected_outcome = mission.mission.header.expected_outcome;
  record.provenance = run::MakeProvenance(cfg.mission_path, mission.mission.header.vehicle_path,
                                          mission.mission.header.seed, run::OverrideOrigins(cfg.overrides));
  record.details["link"] = ep.Describe();
  return record;
}

void AddTimingDetails(const LoopState& st, const std::optional<RealtimeSetup>& rt, run::RunRecord& record) {
  record.details["timing"] = {{"periods_without_fresh_command", st.no_command}, {"slips", st.slips},
                              {"max_release_lateness_us", static_cast<double>(st.max_lateness_ns) * 1e-3},
                              {"max_release_lateness_step", st.max_lateness_step},
                              {"lockstep_resends", st.resends}, {"stale_commands", st.stale_commands}};
  if (rt) {
    record.details["timing"]["realtime_granted"] = rt->fifo;
    record.details["timing"]["memory_locked"] = rt->memory_locked;
    record.details["timing"]["notes"] = rt->notes;
  }
}

}  // namespace

int RunSvfVehicle(const SvfVehicleConfig& cfg) {
  LoadedMission mission;
  try {
    mission = LoadSimMission(cfg.mission_path, cfg.vehicle_override, cfg.overrides);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  }
  const TimeNs dt_ns = mission.mission.header.period_ns;  // the header both sides read
  const TimeNs peer_timeout_ns = SecondsToNs(cfg.peer_timeout_s);
  std::optional<link::LinkEndpoint> ep;
  std::unique_ptr<link::LinkRecordWriter> recorder;
  if (!OpenLink(cfg, peer_timeout_ns, ep, recorder)) return 2;
  if (!ep->PtySlavePath().empty()) {
    std::printf("pty %s\n", ep->PtySlavePath().c_str());  // for a launcher that did not create it
    std::fflush(stdout);
  }
  fs::create_directories(cfg.out_dir);
  const fs::path out(cfg.out_dir);
  // The simulator's half of the run record (svf_verdict joins it with the flight software's).
  run::RunRecord record = NewSimRecord(cfg, mission, *ep);

  link::HandshakeParams hp;
  hp.role = link::Role::kVehicleSim;
  hp.mode = cfg.realtime ? link::RunMode::kRealtime : link::RunMode::kLockstep;
  hp.period_ns = static_cast<std::uint32_t>(dt_ns);
  hp.timeout_ns = SecondsToNs(cfg.handshake_timeout_s);
  const link::HandshakeOutcome hs = ep->Handshake(hp);
  if (!hs.Ok()) {
    std::cerr << "vehicle_sim: link handshake failed: " << hs.reason << '\n';
    record.valid = false;
    record.invalid_reason = "handshake: " + hs.reason;
    record.invalid_kind = run::InvalidKind::kHandshake;
    run::WriteSummary(out, record);
    return hs.state == link::HandshakeState::kRefused ? 2 : 3;
  }
  if (!hs.run_id.empty()) record.run_id = hs.run_id;
  std::fprintf(stderr, "vehicle_sim: link up (%s, %s)\n", ep->Describe().c_str(),
               cfg.realtime ? "realtime" : "lockstep");

  VehicleSimulator sim(mission.vehicle, mission.mission);
  SimLog log((out / "log.csv").string());
  // After the set-up that allocates (simulator, log file): the loop's pages are then locked.
  std::optional<RealtimeSetup> rt;
  if (cfg.realtime) {
    rt = SetUpRealtime();
    for (const auto& n : rt->notes) std::fprintf(stderr, "vehicle_sim: %s\n", n.c_str());
  }
  RunEndDetector run_end(SecondsToNs(mission.mission.header.duration_s), SecondsToNs(cfg.linger_s));
  msg::StreamDigest digest;
  LoopState st;
  const link::ValidityLimits limits;
  RealtimeReleases releases(dt_ns, peer_timeout_ns, limits);
  SimFactsTracker sim_facts(sim.Truth());
  const auto wall0 = std::chrono::steady_clock::now();

  std::uint32_t k = 0;  // the step of the next frame
  for (;; ++k) {
    msg::SensorFrame frame = sim.Sense();
    frame.step = k;
    (void)ep->Send(frame);
    if (cfg.realtime) {
      releases.Release(*ep, k, st);
    } else {
      AwaitLockstepCommand(*ep, frame, peer_timeout_ns, st);
    }
    if (st.invalid) {
      ++k;  // frame k was sent: the end-of-run frame comes after it
      break;
    }
    digest.Add(st.cmd);
    log.Write(sim.Truth(), st.cmd, k);
    (void)sim.Advance(sim.Now() + dt_ns, st.cmd);
    sim_facts.Update(sim.Truth());
    if (run_end.Update(sim.Now(), sim.Truth().engine_state, st.cmd.mode)) {
      ++k;
      break;
    }
  }
  SendEndOfRun(*ep, sim, k);
  log.Flush();

  const link::LinkStats ls = ep->Stats();
  if (cfg.realtime) {
    releases.Finish(*ep, k, st);
    record.link_health = releases.Health(ls, st);
  }
  record.valid = !st.invalid;
  if (st.invalid) {
    record.invalid_reason = st.invalid->reason;
    record.invalid_kind = st.invalid->kind;
  }
  AddSimOutputs(sim, sim_facts, record);
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  record.command_digest = digest.Hex();
  record.commands = digest.Count();
  AddTimingDetails(st, rt, record);
  record.details["counters"]["link"] = link::ToJson(ls);
  if (recorder) record.details["link_recording"] = link::CloseRecording(*recorder, cfg.record_link_path, "vehicle_sim");
  run::WriteSummary(out, record);
  WriteResolvedConfig(out, mission);
  if (cfg.write_mat) (void)mat::WriteRunLogsMat(out);
  std::fprintf(stderr, "vehicle_sim: %s, %llu commands, digest %s\n",
               st.invalid ? st.invalid->reason.c_str() : "run complete",
               static_cast<unsigned long long>(digest.Count()), digest.Hex().c_str());
  std::fprintf(stderr, "vehicle_sim: %s\n", link::SummaryLine(ls).c_str());
  return st.invalid ? 3 : 0;
}

}  // namespace fsvf::vsim
