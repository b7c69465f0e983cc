#include "flight_sw/app/topology.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"
#include "common/msg/digest.hpp"
#include "common/params/mission_header.hpp"
#include "flight_sw/app/progress.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/core/flight_software.hpp"
#include "flight_sw/core/plan_record.hpp"
#include "flight_sw/executive/executive.hpp"
#include "flight_sw/executive/fsw_adapters.hpp"
#include "common/time/monotonic_clock.hpp"
#include "link/frame_freshness.hpp"
#include "link/link_endpoint.hpp"
#include "link/link_recording.hpp"
#include "link/realtime_health.hpp"
#include "link/link_stats_json.hpp"
#include "common/run/run_record.hpp"
#include "common/mat/log_mat.hpp"
#include "flight_sw/core/fsw_run_outputs.hpp"

namespace fsvf::app {
namespace {

namespace fs = std::filesystem;

/// VmRSS of this process [kB] (0 if /proc is not there).
long ResidentKb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      f >> kb;
      return kb;
    }
    f.ignore(4096, '\n');
  }
  return 0;
}

/// Keeps a PlanRecord of every solve (plans.json, summary) around the real solver. Solve runs on the
/// executive's solver thread; Records() is read after the executive has stopped.
class RecordingPlanSolver : public exec::PlanSolver {
 public:
  explicit RecordingPlanSolver(exec::PlanSolver& inner) : inner_(inner) {}
  guidance::PlanResult Solve(const guidance::PlanRequest& request) override {
    guidance::PlanResult result = inner_.Solve(request);
    const std::lock_guard<std::mutex> lock(mutex_);
    records_.push_back(fsw::MakePlanRecord(request, result));
    return result;
  }
  std::vector<fsw::PlanRecord> Records() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return records_;
  }

 private:
  exec::PlanSolver& inner_;
  std::mutex mutex_;
  std::vector<fsw::PlanRecord> records_;
};

/// Non-empty bins of a histogram: "bin_start {us},count {-}" (the soak report sums them over runs).
void WriteHistogram(const fs::path& path, const exec::Histogram& h) {
  std::ofstream f(path);
  f << "bin_start {us},count {-}\n";
  for (int i = 0; i <= h.Bins(); ++i) {
    if (const std::uint64_t c = h.BinCount(i); c > 0) {
      f << static_cast<double>(i * h.BinNs()) * 1e-3 << ',' << c << '\n';
    }
  }
}

/// Flight log rows to flight_log.csv (CsvLogWriter) on the logger thread (real time) or inline (lockstep).
/// ... and each row to the live progress line, if one is wanted (--progress).
class CsvLogSink : public exec::LogSink {
 public:
  CsvLogSink(const fs::path& path, ProgressLine* progress) : file_(path), progress_(progress) {}
  void Write(std::uint64_t /*seq*/, const fsw::FlightLogRow& row) override {
    file_.Write(row);
    if (progress_ != nullptr) progress_->OnRow(row);
  }
  void Close() { file_.Close(); }

 private:
  fsw::FlightLogFile file_;
  ProgressLine* progress_;
};

/// The link as the executive's frame source and command sink (both on the G&C thread).
class LinkIo : public exec::FrameSource, public exec::CommandSink {
 public:
  LinkIo(link::LinkEndpoint& ep, TimeNs period_ns)
      : ep_(ep), fresh_(link::FrameSchedule::kRealtime, period_ns, MonotonicNowNs()) {}
  bool Poll(msg::SensorFrame& out) override {
    // Latest wins by step: everything the transport holds is read; only a frame newer than the last
    // one acted on, and no further ahead than the simulator can be, is taken.
    const TimeNs now = MonotonicNowNs();
    const link::DrainResult d = ep_.DrainLatest(fresh_.MaxPlausibleStep(now));
    if (d.status == link::PollStatus::kPeerLost) peer_.store(link::PeerEnd::kLost);
    if (d.status == link::PollStatus::kPeerClosed) peer_.store(link::PeerEnd::kClosed);
    if (d.status == link::PollStatus::kError) peer_.store(link::PeerEnd::kError);
    future_frames_.fetch_add(d.beyond_step, std::memory_order_relaxed);
    if (d.end_of_run_step) {
      if (fresh_.EndsRun(*d.end_of_run_step, now)) {
        ended_.store(true);
        return false;
      }
      stale_ends_.fetch_add(1, std::memory_order_relaxed);  // another run's end: ignored
    }
    if (!d.frame || d.frame->end_of_run != 0) return false;
    if (fresh_.OnFrame(d.frame->step, now) != link::FrameVerdict::kNew) {
      stale_frames_.fetch_add(1, std::memory_order_relaxed);  // not newer than the last one: skip
      return false;
    }
    out = *d.frame;
    return true;
  }
  void Send(const msg::ActuatorCommand& cmd) override {
    digest_.Add(cmd);
    (void)ep_.Send(cmd);
  }
  [[nodiscard]] bool Ended() const { return ended_.load(); }
  [[nodiscard]] link::PeerEnd Peer() const { return peer_.load(); }
  [[nodiscard]] const msg::StreamDigest& Digest() const { return digest_; }
  [[nodiscard]] nlohmann::json Counters() const {
    return {{"stale_frames", stale_frames_.load()}, {"future_frames", future_frames_.load()},
            {"stale_end_of_run", stale_ends_.load()}};
  }

 private:
  link::LinkEndpoint& ep_;
  link::FrameFreshness fresh_;
  std::atomic<std::uint64_t> stale_frames_{0};
  std::atomic<std::uint64_t> future_frames_{0};
  std::atomic<std::uint64_t> stale_ends_{0};
  std::atomic<bool> ended_{false};
  std::atomic<link::PeerEnd> peer_{link::PeerEnd::kNone};
  msg::StreamDigest digest_;
};

/// How a run ended: valid, or the first broken rule.
struct RunEnd {
  std::optional<link::Invalidity> invalid;
  std::string digest;
  std::uint64_t commands = 0;
};

/// Lockstep: one command per frame; plans solved before the answer (as in the FES). A re-sent frame
/// is answered again; a frame of another step (another run, a replay) is skipped and counted.
RunEnd RunLockstep(link::LinkEndpoint& ep, fsw::FlightSoftware& core, RecordingPlanSolver& solver, CsvLogSink& log,
                   TimeNs peer_timeout_ns, TimeNs period_ns, bool replay, run::RunRecord& record) {
  RunEnd end;
  msg::StreamDigest d;
  std::uint64_t seq = 0, skipped = 0, stale_ends = 0;
  msg::ActuatorCommand last{};
  link::FrameFreshness fresh(replay ? link::FrameSchedule::kReplay : link::FrameSchedule::kLockstep, period_ns, 0);
  for (;;) {
    const link::PollResult r = ep.Poll(peer_timeout_ns);
    if (r.status == link::PollStatus::kTimeout) continue;
    if (r.status != link::PollStatus::kMessage) {
      end.invalid = link::LinkEndInvalidity(r.status);
      break;
    }
    const auto* frame = std::get_if<msg::SensorFrame>(&r.message);
    if (frame == nullptr) continue;
    if (frame->end_of_run != 0) {
      if (fresh.EndsRun(frame->step, 0)) break;
      ++stale_ends;
      continue;
    }
    const link::FrameVerdict v = fresh.OnFrame(frame->step, 0);
    if (v == link::FrameVerdict::kRepeat) {  // the simulator re-sent a frame (UDP loss)
      (void)ep.Send(last);
      continue;
    }
    if (v != link::FrameVerdict::kNew) {
      ++skipped;
      continue;
    }
    last = core.Step(*frame);
    if (auto req = core.TakePlanRequest()) core.OfferPlanResult(solver.Solve(*req));
    d.Add(last);
    (void)ep.Send(last);
    log.Write(seq++, core.LastLog());
  }
  record.details["lockstep"] = {{"frames_skipped", skipped}, {"stale_end_of_run", stale_ends}};
  end.digest = d.Hex();
  end.commands = d.Count();
  return end;
}

/// The executive's timing figures for the record.
void AddExecutiveDetails(const exec::Executive& executive, bool memory_locked, run::RunRecord& record) {
  const exec::ExecutiveStats s = executive.Stats();
  record.details["executive"] = {{"cycles", s.cycles}, {"steps", s.steps},
                                 {"frames_missing", s.frames_missing}, {"overruns", s.overruns},
                                 {"slips", s.slips}, {"slips_during_solve", s.slips_during_solve},
                                 {"solves", s.solves},
                                 {"requests_overwritten", s.requests_overwritten},
                                 {"log_rows_written", s.log_rows_written},
                                 {"log_rows_dropped", s.log_rows_dropped}, {"log_gaps", s.log_gaps},
                                 {"gnc_page_faults", s.gnc_page_faults},
                                 {"gnc_cycles_with_faults", s.gnc_cycles_with_faults},
                                 {"gnc_first_fault_cycle", s.gnc_first_fault_cycle ? nlohmann::json(*s.gnc_first_fault_cycle)
                                                                                   : nlohmann::json(nullptr)},
                                 {"realtime_granted", executive.RealtimeGranted()},
                                 {"memory_locked", memory_locked},
                                 {"notes", executive.Notes()}};
  auto us = [](TimeNs ns) { return static_cast<double>(ns) * 1e-3; };
  const exec::Histogram& lat = executive.WakeupLatency();
  const exec::Histogram& exe = executive.ExecutionTime();
  record.details["wakeup_latency_us"] = {{"p50", us(lat.Quantile(0.5))}, {"p99", us(lat.Quantile(0.99))},
                                         {"p999", us(lat.Quantile(0.999))}, {"max", us(lat.Max())}};
  record.details["execution_time_us"] = {{"p50", us(exe.Quantile(0.5))}, {"p99", us(exe.Quantile(0.99))},
                                         {"max", us(exe.Max())}};
}

/// Real time: the executive's periodic task, solver worker and logger; the main thread watches
/// resident memory until the simulator ends the run or the link is gone.
RunEnd RunRealtime(link::LinkEndpoint& ep, fsw::FlightSoftware& core, RecordingPlanSolver& solver, CsvLogSink& log,
                   const fsw::FlightSwParams& params, TimeNs peer_timeout_ns, const fs::path& out,
                   run::RunRecord& record) {
  const auto wall0 = std::chrono::steady_clock::now();
  LinkIo io(ep, params.period_ns);
  exec::FlightSoftwareCore gnc(core);
  exec::ExecutiveParams xp;
  xp.period_ns = params.period_ns;
  exec::Executive executive(gnc, io, io, solver, log, xp);
  executive.Start();
  const bool memory_locked = executive.MemoryLocked();  // Stop() unlocks: read it while running
  for (const auto& n : executive.Notes()) std::fprintf(stderr, "flight_sw: %s\n", n.c_str());
  // The main thread only watches: resident memory once a second (growth = leak in the loop).
  std::vector<std::pair<double, long>> rss;
  auto last_sample = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  while (!io.Ended() && io.Peer() == link::PeerEnd::kNone) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto now = std::chrono::steady_clock::now();
    if (now - last_sample >= std::chrono::seconds(1)) {
      last_sample = now;
      rss.emplace_back(std::chrono::duration<double>(now - wall0).count(), ResidentKb());
    }
  }
  executive.Stop();
  {
    std::ofstream f(out / "rss.csv");
    f << "t {s},rss {kB}\n";
    for (const auto& [t, kb] : rss) f << t << ',' << kb << '\n';
  }
  // Growth after the start-up transient (first plans, log buffers): from the 5 s sample on.
  if (rss.size() > 6) {
    record.details["rss_kb"] = {{"at_5s", rss[5].second}, {"end", rss.back().second},
                                {"growth_after_5s", rss.back().second - rss[5].second}};
  }
  // Validity (docs/svf.md): this process's own stall first (it names itself), then the link.
  const link::LinkStats ls = ep.Stats();
  link::HealthObservation o;
  o.loop_name = "the G&C task";
  o.inbound_name = "sensor frames";
  o.max_wakeup_late_ns = executive.WakeupLatency().Max();
  o.peer = io.Peer();
  o.peer_timeout_ns = peer_timeout_ns;
  o.frames_received = ls.frames_received;
  o.frames_lost = ls.frames_lost;
  o.whole_run = true;
  const link::ValidityLimits limits;
  RunEnd end;
  end.invalid = link::JudgeRealtimeHealth(o, limits);
  run::LinkHealth h;
  h.max_wakeup_lateness_ms = NsToSeconds(o.max_wakeup_late_ns) * 1e3;
  h.frame_loss_fraction = link::FrameLossFraction(ls.frames_received, ls.frames_lost, limits);
  h.frames_superseded = ls.frames_superseded;
  h.frames_late = ls.frames_late;
  h.frames_duplicate = ls.frames_duplicate;
  h.frames_implausible = ls.frames_implausible;
  record.link_health = h;
  record.details["frames"] = io.Counters();
  AddExecutiveDetails(executive, memory_locked, record);
  WriteHistogram(out / "wakeup_latency_hist.csv", executive.WakeupLatency());
  WriteHistogram(out / "execution_time_hist.csv", executive.ExecutionTime());
  WriteHistogram(out / "solve_time_hist.csv", executive.SolveTime());
  end.digest = io.Digest().Hex();
  end.commands = io.Digest().Count();
  return end;
}

}  // namespace

int RunFlightSwApp(const FlightSwAppConfig& cfg) {
  // --- Configuration (start-up errors: exit 2) ---
  // The header and the flight_sw section; the simulator's part is the simulator's to validate.
  MissionDocument mission;
  fsw::FlightSwParams params;
  try {
    mission = LoadMissionDocument(cfg.mission_path, cfg.vehicle_override, cfg.overrides);
    params = fsw::ParseMissionFlightSw(mission.root, mission.header);
  } catch (const ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  }
  if (!cfg.realtime) {
    // Lockstep is deterministic: the wall-clock deadline must never decide the flight.
    params.guidance.solver.deadline_s = std::max(params.guidance.solver.deadline_s, 60.0);
  }
  const TimeNs peer_timeout_ns = SecondsToNs(cfg.peer_timeout_s);
  std::optional<link::LinkEndpoint> ep;
  std::unique_ptr<link::LinkRecordWriter> recorder;
  std::optional<link::RunMode> replay_mode;
  const link::EndpointParams ep_params{.role = link::Role::kFlightSw, .peer_timeout_ns = peer_timeout_ns};
  try {
    if (!cfg.replay_path.empty()) {
      if (cfg.realtime) throw ConfigError("--replay '" + cfg.replay_path + "': replays run in lockstep only");
      link::Recording rec = link::ReadRecording(cfg.replay_path);
      if (rec.role != 2) {
        throw ConfigError("--replay '" + cfg.replay_path + "': recorded by " +
                          (rec.role == 1 ? std::string("vehicle_sim") : "role " + std::to_string(rec.role)) +
                          ", not flight_sw: it holds commands, flight_sw replays sensor frames");
      }
      // The replay runs the lockstep loop whatever the recorded run was: agree with the recorded
      // peer's mode (a real-time recording replays its frames, not its solver timing).
      if (const auto h = link::FirstHandshake(rec)) replay_mode = static_cast<link::RunMode>(h->mode);
      if (rec.truncated) std::fprintf(stderr, "flight_sw: --replay %s: cut short, replaying its whole chunks\n",
                                      cfg.replay_path.c_str());
      ep.emplace(std::make_unique<link::ReplayTransport>(std::move(rec), "replay " + cfg.replay_path), ep_params);
    } else {
      ep.emplace(link::LinkEndpoint::Open(cfg.link_spec, ep_params));
    }
    if (!cfg.record_link_path.empty()) {
      recorder = std::make_unique<link::LinkRecordWriter>(cfg.record_link_path, 2);
      ep->SetRecorder(recorder.get());
    }
  } catch (const ConfigError& e) {
    std::cerr << "flight_sw: " << e.what() << '\n';
    return 2;
  }
  fs::create_directories(cfg.out_dir);
  const fs::path out(cfg.out_dir);

  // --- Components ---
  fsw::FlightSoftware core(mission.vehicle, params);
  exec::OptimalPlanSolver optimal(params.guidance.solver);
  RecordingPlanSolver solver(optimal);
  // The flight software's half of the run record (svf_verdict joins it with the simulator's).
  run::RunRecord record;
  record.kind = cfg.realtime ? run::RunKind::kSvfRealtime : run::RunKind::kSvfLockstep;
  record.producer = "flight_sw";
  record.mission = mission.header.name;
  record.expected_outcome = mission.header.expected_outcome;
  record.provenance = run::MakeProvenance(cfg.mission_path, mission.header.vehicle_path, mission.header.seed,
                                          run::OverrideOrigins(cfg.overrides));
  record.details["link"] = ep->Describe();

  // --- Handshake (schema hash, mode, period) ---
  link::HandshakeParams hp;
  hp.role = link::Role::kFlightSw;
  hp.mode = cfg.realtime ? link::RunMode::kRealtime : link::RunMode::kLockstep;
  if (replay_mode) hp.mode = *replay_mode;
  hp.period_ns = static_cast<std::uint32_t>(params.period_ns);
  hp.timeout_ns = SecondsToNs(cfg.handshake_timeout_s);
  msg::Handshake local = link::MakeHandshake(hp, 0);
  if (cfg.inject_schema_mismatch) {
    local.sensor_frame_hash ^= 0x1u;
    local.schema_hash ^= 0x1u;
  }
  const link::HandshakeOutcome hs = ep->Handshake(hp, local);
  if (!hs.Ok()) {
    std::cerr << "flight_sw: link handshake failed: " << hs.reason << '\n';
    record.valid = false;
    record.invalid_reason = "handshake: " + hs.reason;
    record.invalid_kind = run::InvalidKind::kHandshake;
    run::WriteSummary(out, record);
    return hs.state == link::HandshakeState::kRefused ? 2 : 3;
  }
  if (!hs.run_id.empty()) record.run_id = hs.run_id;
  std::fprintf(stderr, "flight_sw: link up (%s, %s)\n", ep->Describe().c_str(),
               cfg.realtime ? "realtime" : "lockstep");

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> progress_file(nullptr, &std::fclose);
  std::optional<ProgressLine> progress;
  if (!cfg.progress_path.empty()) {
    progress_file.reset(std::fopen(cfg.progress_path.c_str(), "w"));
    if (progress_file) progress.emplace(progress_file.get(), params.targets.pads);
    else std::fprintf(stderr, "flight_sw: --progress %s: cannot open (no progress lines)\n", cfg.progress_path.c_str());
  }
  CsvLogSink log(out / "flight_log.csv", progress ? &*progress : nullptr);
  const auto wall0 = std::chrono::steady_clock::now();
  const RunEnd end = cfg.realtime ? RunRealtime(*ep, core, solver, log, params, peer_timeout_ns, out, record)
                                  : RunLockstep(*ep, core, solver, log, peer_timeout_ns, params.period_ns,
                                                !cfg.replay_path.empty(), record);

  // --- Outputs ---
  log.Close();
  record.valid = !end.invalid;
  if (end.invalid) {
    record.invalid_reason = end.invalid->reason;
    record.invalid_kind = end.invalid->kind;
  }
  record.command_digest = end.digest;
  record.commands = end.commands;
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::vector<fsw::PlanRecord> plans = solver.Records();
  fsw::WriteFlightSwOutputs(out, mission.header.name, core, plans, record);
  record.details["counters"]["link"] = link::ToJson(ep->Stats());
  if (recorder) record.details["link_recording"] = link::CloseRecording(*recorder, cfg.record_link_path, "flight_sw");
  if (!cfg.replay_path.empty()) record.details["replay_of"] = cfg.replay_path;
  run::WriteSummary(out, record);
  if (cfg.write_mat) (void)mat::WriteRunLogsMat(out);
  std::fprintf(stderr, "flight_sw: %s, %llu commands, digest %s\n",
               end.invalid ? end.invalid->reason.c_str() : "run complete",
               static_cast<unsigned long long>(end.commands), end.digest.c_str());
  std::fprintf(stderr, "flight_sw: %s\n", link::SummaryLine(ep->Stats()).c_str());
  return end.invalid ? 3 : 0;
}

}  // namespace fsvf::app
