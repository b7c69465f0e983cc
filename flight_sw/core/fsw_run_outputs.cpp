#include "flight_sw/core/fsw_run_outputs.hpp"

#include <stdexcept>
#include <string>

#include "common/msg/messages.hpp"
#include "flight_sw/mvm/mode_selector.hpp"
#include "flight_sw/mvm/target_manager.hpp"

namespace fsvf::fsw {

FlightLogFile::FlightLogFile(const std::filesystem::path& path)
    : path_(path), out_(path), writer_(out_) {
  if (!out_) throw std::runtime_error(path.string() + ": cannot open for writing");
}

void FlightLogFile::Close() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed");
}

run::FswFacts FswFactsOf(const std::vector<MvmEvent>& events, mvm::Mode final_mode) {
  run::FswFacts f;
  f.mode_sequence.push_back(mvm::ModeCode(mvm::Mode::kEngineOff));
  for (const MvmEvent& e : events) {
    switch (e.kind) {
      case MvmEventKind::kTransition:
        f.mode_sequence.push_back(e.to_mode);
        break;
      case MvmEventKind::kPlanApplied:
      case MvmEventKind::kPlanFailed:
        f.plans.push_back({.id = e.plan_id,
                           .t_s = NsToSeconds(e.t_ns),
                           .applied = e.kind == MvmEventKind::kPlanApplied,
                           .what = e.what,
                           .reason = e.detail,
                           .solve_ms = e.solve_ms,
                           .iterations = e.iterations});
        break;
      case MvmEventKind::kEmergency:
        f.emergency = true;
        break;
      case MvmEventKind::kInfeasible:
        // The last declaration stands (a thrust declaration may follow an unreachable pad).
        f.declared_infeasibility = std::string(e.what);
        f.declared_at_s = NsToSeconds(e.t_ns);
        f.safe_action = std::string(e.detail);
        break;
      case MvmEventKind::kRetarget:
        if (std::string(e.what) == "accepted") ++f.retargets_accepted;
        if (std::string(e.what) == "rejected") ++f.retargets_rejected;
        break;
      default:
        break;
    }
  }
  f.final_mode = mvm::ModeCode(final_mode);
  return f;
}

nlohmann::json ToJson(const FlightSwCounters& c) {
  return {{"steps", c.steps},
          {"plans_requested", c.plans_requested},
          {"plans_applied", c.plans_applied},
          {"plans_failed", c.plans_failed},
          {"plans_discarded", c.plans_discarded},
          {"requests_overwritten", c.requests_overwritten},
          {"events_dropped", c.events_dropped},
          {"non_monotonic_frames", c.non_monotonic_frames},
          {"retargets_accepted", c.retargets_accepted},
          {"retargets_rejected", c.retargets_rejected},
          {"diverts", c.diverts},
          {"braking_handovers", c.braking_handovers},
          {"touchdown_gate_holds", c.touchdown_gate_holds}};
}

namespace {

/// What the integer codes of flight_log.csv and events.csv mean (beside them: flight_log.codes.json).
nlohmann::json LogCodesJson(const FlightSwParams& params) {
  using nlohmann::json;
  json mode = json::object(), phase = json::object(), request = json::object(), state = json::object(),
       solver = json::object(), pad = json::object();
  for (int i = 0; i < mvm::kModeCount; ++i) {
    const mvm::Mode m = mvm::ModeFromIndex(i);
    mode[std::to_string(mvm::ModeCode(m))] = mvm::ModeName(m);
  }
  for (const auto p : {mvm::Phase::kAscent, mvm::Phase::kDescent}) {
    phase[std::to_string(static_cast<int>(p))] = mvm::PhaseName(p);
  }
  for (int r = 0; r <= 2; ++r) request[std::to_string(r)] = msg::EngineRequestName(static_cast<msg::EngineRequest>(r));
  for (int e = 0; e <= 3; ++e) state[std::to_string(e)] = msg::EngineStateName(static_cast<msg::EngineState>(e));
  for (int e = 0; e <= 4; ++e) solver[std::to_string(e)] = SolverEventName(static_cast<SolverEvent>(e));
  for (std::size_t i = 0; i < params.targets.pads.size(); ++i) pad[std::to_string(i)] = params.targets.pads[i].name;
  return {{"describes", {"flight_log.csv", "events.csv"}},
          {"columns", {{"mode {-}", "mode"}, {"from_mode {-}", "mode"}, {"to_mode {-}", "mode"},
                       {"phase {-}", "phase"}, {"engine_request {-}", "engine_request"},
                       {"engine_state {-}", "engine_state"}, {"solver_event {-}", "solver_event"},
                       {"landing_pad {-}", "pad"}, {"pad {-}", "pad"}}},
          {"mode", mode}, {"phase", phase}, {"engine_request", request}, {"engine_state", state},
          {"solver_event", solver}, {"pad", pad}};
}

}  // namespace

void WriteFlightSwOutputs(const std::filesystem::path& dir, const std::string& mission_name,
                          const FlightSoftware& core, std::vector<PlanRecord>& plans,
                          run::RunRecord& record) {
  MarkApplied(core.Events(), plans);
  record.fsw = FswFactsOf(core.Events(), core.Mode());
  record.details["counters"]["flight_software"] = ToJson(core.Counters());
  record.details["solves"] = PlanRecordsJson(plans);
  if (dir.empty()) return;
  std::string events = EventsCsvHeader() + "\n";
  for (const auto& e : core.Events()) AppendEventCsv(e, events);
  run::WriteTextFile(dir / "events.csv", events);
  run::WriteTextFile(dir / "plans.json", PlansJson(mission_name, core.Params(), plans).dump(1) + "\n");
  run::WriteTextFile(dir / "flight_log.codes.json", LogCodesJson(core.Params()).dump(1) + "\n");
}

}  // namespace fsvf::fsw
