#include "flight_sw/app/topology.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"
#include "common/msg/digest.hpp"
#include "common/params/mission_params.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/core/flight_software.hpp"
#include "flight_sw/core/plan_record.hpp"
#include "flight_sw/executive/executive.hpp"
#include "flight_sw/executive/fsw_adapters.hpp"
#include "link/link_endpoint.hpp"

namespace fsvf::app {
namespace {

namespace fs = std::filesystem;

nlohmann::json LinkJson(const link::LinkStats& s) {
  return {{"frames_in", s.frames_in},           {"frames_out", s.frames_out},
          {"bytes_in", s.bytes_in},             {"bytes_out", s.bytes_out},
          {"crc_errors", s.crc_errors},         {"bad_length", s.bad_length},
          {"bad_version", s.bad_version},       {"unknown_id", s.unknown_id},
          {"bad_value", s.bad_value},           {"resyncs", s.resyncs},
          {"bytes_discarded", s.bytes_discarded}, {"sequence_gaps", s.sequence_gaps},
          {"frames_lost", s.frames_lost},       {"frames_dropped_out", s.frames_dropped_out},
          {"write_errors", s.write_errors},     {"read_errors", s.read_errors},
          {"peer_loss_events", s.peer_loss_events}, {"peer_closed_events", s.peer_closed_events},
          {"max_interarrival_ms", NsToSeconds(s.max_interarrival_ns) * 1e3}};
}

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
  fsw::PlanResult Solve(const fsw::PlanRequest& request) override {
    fsw::PlanResult result = inner_.Solve(request);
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

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
}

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

/// Flight log rows to CSV on the logger thread (real time) or inline (lockstep).
class CsvLogSink : public exec::LogSink {
 public:
  explicit CsvLogSink(const fs::path& path) : out_(path) {
    if (!out_) throw std::runtime_error(path.string() + ": cannot open for writing");
    out_ << fsw::CsvHeader() << '\n';
    line_.reserve(2048);
  }
  void Write(std::uint64_t /*seq*/, const fsw::FlightLogRow& row) override {
    line_.clear();
    fsw::AppendCsvRow(row, line_);
    out_ << line_;
  }

 private:
  std::ofstream out_;
  std::string line_;
};

/// The link as the executive's frame source and command sink (both on the G&C thread).
class LinkIo : public exec::FrameSource, public exec::CommandSink {
 public:
  LinkIo(link::LinkEndpoint& ep, TimeNs peer_timeout_ns) : ep_(ep), peer_timeout_ns_(peer_timeout_ns) {}
  bool Poll(msg::SensorFrame& out) override {
    bool got = false;
    for (int i = 0; i < 16; ++i) {  // drain what arrived; the newest frame wins
      link::PollResult r = ep_.Poll(0);
      if (r.status == link::PollStatus::kMessage) {
        if (const auto* f = std::get_if<msg::SensorFrame>(&r.message)) {
          if (f->end_of_run != 0) {
            ended_.store(true);
            return false;
          }
          out = *f;
          got = true;
          last_frame_ns_ = f->t_ns;
        }
        continue;
      }
      if (r.status == link::PollStatus::kPeerLost || r.status == link::PollStatus::kPeerClosed) {
        lost_.store(true);
      }
      break;
    }
    return got;
  }
  void Send(const msg::ActuatorCommand& cmd) override {
    digest_.Add(cmd);
    (void)ep_.Send(cmd);
  }
  [[nodiscard]] bool Ended() const { return ended_.load(); }
  [[nodiscard]] bool Lost() const { return lost_.load(); }
  [[nodiscard]] const msg::StreamDigest& Digest() const { return digest_; }

 private:
  link::LinkEndpoint& ep_;
  TimeNs peer_timeout_ns_;
  TimeNs last_frame_ns_ = 0;
  std::atomic<bool> ended_{false};
  std::atomic<bool> lost_{false};
  msg::StreamDigest digest_;
};

nlohmann::json EventsJson(const fsw::FlightSoftware& core) {
  nlohmann::json plans = nlohmann::json::array();
  std::vector<int> modes = {-1};
  for (const auto& e : core.Events()) {
    if (e.kind == fsw::MvmEventKind::kTransition) modes.push_back(e.to_mode);
    if (e.kind == fsw::MvmEventKind::kPlanApplied || e.kind == fsw::MvmEventKind::kPlanFailed) {
      plans.push_back({{"id", e.plan_id}, {"t_s", NsToSeconds(e.t_ns)},
                       {"event", fsw::MvmEventKindName(e.kind)}, {"what", e.what},
                       {"reason", e.detail}, {"solve_ms", e.value}, {"iterations", e.iterations}});
    }
  }
  bool emergency = false;
  for (const auto& e : core.Events()) emergency |= e.kind == fsw::MvmEventKind::kEmergency;
  return {{"plans", plans}, {"mode_sequence", modes}, {"emergency", emergency},
          {"final_mode", static_cast<int>(core.Mode())}};
}

}  // namespace

int RunFlightSwApp(const FlightSwAppConfig& cfg) {
  // --- Configuration (start-up errors: exit 2) ---
  LoadedMission mission;
  fsw::FlightSwParams params;
  try {
    mission = LoadSimMission(cfg.mission_path, cfg.vehicle_override);
    params = fsw::ParseMissionFlightSw(mission.mission_root);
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
  try {
    ep.emplace(link::LinkEndpoint::Open(
        cfg.link_spec, {.role = link::Role::kFlightSw, .peer_timeout_ns = peer_timeout_ns}));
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
  nlohmann::json summary;
  summary["mode"] = cfg.realtime ? "realtime" : "lockstep";
  summary["link"] = ep->Describe();
  summary["mission"] = mission.mission.name;
  summary["git_revision"] = FSVF_GIT_REVISION;

  // --- Handshake (schema hash, mode, period) ---
  link::HandshakeParams hp;
  hp.role = link::Role::kFlightSw;
  hp.mode = cfg.realtime ? link::RunMode::kRealtime : link::RunMode::kLockstep;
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
    summary["valid"] = false;
    summary["invalid_reason"] = "handshake: " + hs.reason;
    WriteText(out / "summary.json", summary.dump(2) + "\n");
    return hs.state == link::HandshakeState::kRefused ? 2 : 3;
  }
  std::fprintf(stderr, "flight_sw: link up (%s, %s)\n", ep->Describe().c_str(),
               cfg.realtime ? "realtime" : "lockstep");

  CsvLogSink log(out / "flight_log.csv");
  bool valid = true;
  std::string invalid_reason;
  std::string digest;
  std::uint64_t commands = 0;
  const auto wall0 = std::chrono::steady_clock::now();

  if (!cfg.realtime) {
    // --- Lockstep: one command per frame; plans solved before the next frame (as in the FES) ---
    msg::StreamDigest d;
    std::uint64_t seq = 0;
    msg::ActuatorCommand last{};
    bool have_last = false;
    for (;;) {
      const link::PollResult r = ep->Poll(peer_timeout_ns);
      if (r.status == link::PollStatus::kMessage) {
        const auto* frame = std::get_if<msg::SensorFrame>(&r.message);
        if (frame == nullptr) continue;
        if (frame->end_of_run != 0) break;
        if (have_last && frame->step == last.step) {  // the simulator re-sent a frame (UDP loss)
          (void)ep->Send(last);
          continue;
        }
        last = core.Step(*frame);
        have_last = true;
        if (auto req = core.TakePlanRequest()) core.OfferPlanResult(solver.Solve(*req));
        d.Add(last);
        (void)ep->Send(last);
        log.Write(seq++, core.LastLog());
        continue;
      }
      if (r.status == link::PollStatus::kTimeout) continue;
      valid = false;
      invalid_reason = std::string("link: ") + link::PollStatusName(r.status);
      break;
    }
    digest = d.Hex();
    commands = d.Count();
  } else {
    // --- Real time: the executive's periodic task, solver worker and logger ---
    LinkIo io(*ep, peer_timeout_ns);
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
    while (!io.Ended() && !io.Lost()) {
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
      summary["rss_kb"] = {{"at_5s", rss[5].second}, {"end", rss.back().second},
                           {"growth_after_5s", rss.back().second - rss[5].second}};
    }
    if (io.Lost()) {
      valid = false;
      invalid_reason = "link: peer lost";
    }
    const exec::ExecutiveStats s = executive.Stats();
    summary["executive"] = {{"cycles", s.cycles}, {"steps", s.steps},
                            {"frames_missing", s.frames_missing}, {"overruns", s.overruns},
                            {"slips", s.slips}, {"slips_during_solve", s.slips_during_solve},
                            {"solves", s.solves},
                            {"requests_overwritten", s.requests_overwritten},
                            {"log_rows_written", s.log_rows_written},
                            {"log_rows_dropped", s.log_rows_dropped}, {"log_gaps", s.log_gaps},
                            {"realtime_granted", executive.RealtimeGranted()},
                            {"memory_locked", memory_locked},
                            {"notes", executive.Notes()}};
    auto us = [](TimeNs ns) { return static_cast<double>(ns) * 1e-3; };
    const exec::Histogram& lat = executive.WakeupLatency();
    const exec::Histogram& exe = executive.ExecutionTime();
    summary["wakeup_latency_us"] = {{"p50", us(lat.Quantile(0.5))}, {"p99", us(lat.Quantile(0.99))},
                                    {"p999", us(lat.Quantile(0.999))}, {"max", us(lat.Max())}};
    summary["execution_time_us"] = {{"p50", us(exe.Quantile(0.5))}, {"p99", us(exe.Quantile(0.99))},
                                    {"max", us(exe.Max())}};
    digest = io.Digest().Hex();
    commands = io.Digest().Count();
    WriteHistogram(out / "wakeup_latency_hist.csv", lat);
    WriteHistogram(out / "execution_time_hist.csv", exe);
    WriteHistogram(out / "solve_time_hist.csv", executive.SolveTime());
  }

  // --- Outputs ---
  summary["valid"] = valid;
  if (!valid) summary["invalid_reason"] = invalid_reason;
  summary["command_digest"] = digest;
  summary["commands"] = commands;
  summary["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  summary["flight"] = EventsJson(core);
  std::vector<fsw::PlanRecord> plans = solver.Records();
  fsw::MarkApplied(core.Events(), plans);
  summary["solves"] = fsw::PlanRecordsJson(plans);
  summary["link_stats"] = LinkJson(ep->Stats());
  std::string events = fsw::EventsCsvHeader() + "\n";
  for (const auto& e : core.Events()) fsw::AppendEventCsv(e, events);
  WriteText(out / "events.csv", events);
  WriteText(out / "plans.json", fsw::PlansJson(mission.mission.name, params, plans).dump(1) + "\n");
  WriteText(out / "summary.json", summary.dump(2) + "\n");
  std::fprintf(stderr, "flight_sw: %s, %llu commands, digest %s\n",
               valid ? "run complete" : invalid_reason.c_str(),
               static_cast<unsigned long long>(commands), digest.c_str());
  return valid ? 0 : 3;
}

}  // namespace fsvf::app
