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
  try {
    ep.emplace(link::LinkEndpoint::Open(
        cfg.link_spec, {.role = link::Role::kVehicleSim, .peer_timeout_ns = peer_timeout_ns}));
    if (!cfg.record_link_path.empty()) {
      recorder = std::make_unique<link::LinkRecordWriter>(cfg.record_link_path, 1);
      ep->SetRecorder(recorder.get());
    }
  } catch (const ConfigError& e) {
    std::cerr << "vehicle_sim: " << e.what() << '\n';
    return 2;
  }
  if (!ep->PtySlavePath().empty()) {
    std::printf("pty %s\n", ep->PtySlavePath().c_str());  // for a launcher that did not create it
    std::fflush(stdout);
  }
  fs::create_directories(cfg.out_dir);
  const fs::path out(cfg.out_dir);
  // The simulator's half of the run record (svf_verdict joins it with the flight software's).
  run::RunRecord record;
  record.kind = cfg.realtime ? run::RunKind::kSvfRealtime : run::RunKind::kSvfLockstep;
  record.producer = "vehicle_sim";
  record.mission = mission.mission.header.name;
  record.expected_outcome = mission.mission.header.expected_outcome;
  record.provenance = run::MakeProvenance(cfg.mission_path, mission.mission.header.vehicle_path,
                                          mission.mission.header.seed, run::OverrideOrigins(cfg.overrides));
  record.details["link"] = ep->Describe();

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
    run::WriteSummary(out, record);
    return hs.state == link::HandshakeState::kRefused ? 2 : 3;
  }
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
  msg::ActuatorCommand cmd{};
  bool valid = true;
  std::string invalid_reason;
  std::uint64_t no_command = 0, resends = 0, slips = 0, stale_commands = 0;
  TimeNs max_lateness_ns = 0;
  std::uint32_t max_lateness_step = 0;
  const link::ValidityLimits limits;
  link::CommandAgeTracker ages(limits);
  SimFactsTracker sim_facts(sim.Truth());
  const auto wall0 = std::chrono::steady_clock::now();
  const TimeNs resend_ns = 100 * kNsPerMs;  // lockstep over UDP: a lost frame is sent again

  TimeNs next_ns = MonotonicNowNs();
  TimeNs last_valid_ns = next_ns;
  for (std::uint32_t k = 0;; ++k) {
    msg::SensorFrame frame = sim.Sense();
    frame.step = k;
    (void)ep->Send(frame);
    if (!cfg.realtime) {
      // Lockstep: wait for the command answering this frame.
      bool got = false;
      TimeNs waited_ns = 0;
      while (!got) {
        const link::PollResult r = ep->Poll(resend_ns);
        if (r.status == link::PollStatus::kMessage) {
          if (const auto* c = std::get_if<msg::ActuatorCommand>(&r.message)) {
            if (c->step == k) {
              cmd = *c;
              got = true;
            } else {
              ++stale_commands;
            }
          }
          continue;
        }
        if (r.status == link::PollStatus::kTimeout) {
          waited_ns += resend_ns;
          if (waited_ns >= peer_timeout_ns) {
            invalid_reason = "link: no command for step " + std::to_string(k);
            break;
          }
          (void)ep->Send(frame);
          ++resends;
          continue;
        }
        invalid_reason = std::string("link: ") + link::PollStatusName(r.status);
        break;
      }
      if (!got) {
        valid = false;
        break;
      }
    } else {
      // Real time: absolute release times; at each release the newest command wins (unless stale).
      next_ns += dt_ns;
      SleepUntilMonotonicNs(next_ns);
      const TimeNs now = MonotonicNowNs();
      const TimeNs late = now - next_ns;
      if (late > max_lateness_ns) {
        max_lateness_ns = late;
        max_lateness_step = k;
      }
      if (late > limits.max_stall_ns) {
        // This process did not run (SIGSTOP, host overload): its own fault, whatever the peer did.
        invalid_reason = fmt::format("stalled: the simulator loop woke {:.0f} ms late at step {} (limit {:.0f} ms)",
                                     NsToSeconds(late) * 1e3, k, NsToSeconds(limits.max_stall_ns) * 1e3);
        valid = false;
        break;
      }
      if (late > dt_ns) {
        const TimeNs skipped = late / dt_ns;
        slips += static_cast<std::uint64_t>(skipped);
        next_ns += skipped * dt_ns;  // keep the grid; sim time still advances one period
      }
      const link::DrainResult d = ep->DrainLatest();
      if (d.status == link::PollStatus::kPeerClosed || d.status == link::PollStatus::kError) {
        invalid_reason = std::string("link: ") + link::PollStatusName(d.status);
      }
      std::optional<std::uint32_t> fresh;
      if (d.command) fresh = d.command->step;
      const link::CommandDecision decision = ages.OnRelease(k, fresh);
      if (decision == link::CommandDecision::kApply || decision == link::CommandDecision::kApplyLate) {
        cmd = *d.command;
        last_valid_ns = now;
      } else {
        ++no_command;  // the last applied command is held (docs/svf.md)
      }
      if (invalid_reason.empty() && ages.Exceeded()) {
        invalid_reason = fmt::format("command age {} periods at step {} (limit {}): no fresh command from "
                                     "flight_sw in time", ages.AgePeriods(), k, limits.max_command_age_periods);
      }
      if (invalid_reason.empty() && now - last_valid_ns > peer_timeout_ns) {
        invalid_reason = "link: no command for " + std::to_string(cfg.peer_timeout_s) + " s";
      }
      if (!invalid_reason.empty()) {
        valid = false;
        break;
      }
    }
    digest.Add(cmd);
    log.Write(sim.Truth(), cmd);
    (void)sim.Advance(sim.Now() + dt_ns, cmd);
    sim_facts.Update(sim.Truth());
    if (run_end.Update(sim.Now(), sim.Truth().engine_state, cmd.mode)) break;
  }
  // Tell the flight software the run is over (several times: UDP may drop one).
  msg::SensorFrame end = sim.Sense();
  end.end_of_run = 1;
  for (int i = 0; i < 3; ++i) (void)ep->Send(end);
  log.Flush();

  const link::LinkStats ls = ep->Stats();
  if (cfg.realtime) {
    // Commands lost on the way (sequence numbers), judged over the whole run.
    const std::optional<double> loss = link::FrameLossFraction(ls.frames_in, ls.frames_lost, limits);
    if (valid && loss && *loss > limits.max_frame_loss_fraction) {
      valid = false;
      invalid_reason = fmt::format("link: {:.1f} % of the commands lost (limit {:.1f} %)", *loss * 100.0,
                                   limits.max_frame_loss_fraction * 100.0);
    }
    const link::CommandAgeStats& a = ages.Stats();
    run::LinkHealth h;
    h.commands_applied = a.applied;
    h.commands_late = a.late;
    h.commands_stale = a.stale;
    h.periods_held = a.held;
    auto q = [&](double p) -> std::optional<double> {
      if (const auto v = a.Quantile(p)) return static_cast<double>(*v);
      return std::nullopt;
    };
    h.command_age_p50_periods = q(0.5);
    h.command_age_p99_periods = q(0.99);
    h.command_age_max_periods = q(1.0);
    if (a.applied > 0) h.command_in_effect_max_age_periods = static_cast<double>(a.max_age_periods);
    h.max_wakeup_lateness_ms = NsToSeconds(max_lateness_ns) * 1e3;
    h.frame_loss_fraction = loss;
    h.frames_superseded = ls.frames_superseded;
    record.link_health = h;
  }
  record.valid = valid;
  record.invalid_reason = invalid_reason;
  AddSimOutputs(sim, sim_facts, record);
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  record.command_digest = digest.Hex();
  record.commands = digest.Count();
  record.details["timing"] = {{"periods_without_fresh_command", no_command}, {"slips", slips},
                              {"max_release_lateness_us", static_cast<double>(max_lateness_ns) * 1e-3},
                              {"max_release_lateness_step", max_lateness_step},
                              {"lockstep_resends", resends}, {"stale_commands", stale_commands}};
  if (rt) {
    record.details["timing"]["realtime_granted"] = rt->fifo;
    record.details["timing"]["memory_locked"] = rt->memory_locked;
    record.details["timing"]["notes"] = rt->notes;
  }
  record.details["counters"]["link"] = link::ToJson(ls);
  if (recorder) {
    const bool ok = recorder->Close();
    record.details["link_recording"] = {{"file", cfg.record_link_path}, {"chunks", recorder->Chunks()},
                                        {"bytes", recorder->Bytes()}, {"write_errors", recorder->Errors()}};
    if (!ok) std::fprintf(stderr, "vehicle_sim: --record-link %s: write failed\n", cfg.record_link_path.c_str());
  }
  run::WriteSummary(out, record);
  WriteResolvedConfig(out, mission);
  if (cfg.write_mat) (void)mat::WriteRunLogsMat(out);
  std::fprintf(stderr, "vehicle_sim: %s, %llu commands, digest %s\n",
               valid ? "run complete" : invalid_reason.c_str(),
               static_cast<unsigned long long>(digest.Count()), digest.Hex().c_str());
  std::fprintf(stderr, "vehicle_sim: %s\n", link::SummaryLine(ls).c_str());
  return valid ? 0 : 3;
}

}  // namespace fsvf::vsim
