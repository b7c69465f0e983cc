#include "flight_sw/core/flight_log.hpp"

#include <cmath>

#include <charconv>
#include <ostream>

namespace fsvf::fsw {
namespace {

void Num(double x, std::string& out) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x, std::chars_format::general, 10);
  out.append(b, r.ptr);
  out.push_back(',');
}

void Int(long long x, std::string& out) {
  char b[24];
  const auto r = std::to_chars(b, b + sizeof b, x);
  out.append(b, r.ptr);
  out.push_back(',');
}

void V3(const Vec3& v, std::string& out) {
  Num(v.x(), out);
  Num(v.y(), out);
  Num(v.z(), out);
}

// Column names, in the order AppendCsvRow writes them.
constexpr const char* kColumns[] = {
    "t {s}", "step {-}", "mode {-}", "phase {-}", "engine_request {-}", "engine_state {-}",
    "r_up {m}", "r_east {m}", "r_north {m}", "v_up {m/s}", "v_east {m/s}", "v_north {m/s}",
    "mass {kg}", "tilt {deg}",
    "r_ref_up {m}", "r_ref_east {m}", "r_ref_north {m}",
    "v_ref_up {m/s}", "v_ref_east {m/s}", "v_ref_north {m/s}",
    "a_ref_up {m/s^2}", "a_ref_east {m/s^2}", "a_ref_north {m/s^2}",
    "err_r_up {m}", "err_r_east {m}", "err_r_north {m}",
    "err_v_up {m/s}", "err_v_east {m/s}", "err_v_north {m/s}",
    "err_r {m}", "err_v {m/s}",
    "thrust_cmd {N}", "vane_pitch {deg}", "vane_yaw {deg}", "vane_roll {deg}",
    "force_des_up {N}", "force_des_east {N}", "force_des_north {N}", "tilt_cmd {deg}",
    "saturated {-}", "pad_reachable {-}", "landing_pad {-}",
    "active_plan {-}", "plan_time {s}", "outstanding_plan {-}",
    "solver_event {-}", "solver_event_plan {-}", "last_solve_iterations {-}",
    "events {-}",
};

}  // namespace

const char* SolverEventName(SolverEvent e) {
  switch (e) {
    case SolverEvent::kNone: return "none";
    case SolverEvent::kRequested: return "requested";
    case SolverEvent::kApplied: return "applied";
    case SolverEvent::kFailed: return "failed";
    case SolverEvent::kDiscarded: return "discarded";
  }
  return "?";
}

MvmEvent MakeMvmEvent(TimeNs t_ns, MvmEventKind kind, std::int8_t from_mode, std::int8_t to_mode,
                      const char* what, const char* detail, std::int16_t pad, const MvmEventPlan& plan) {
  MvmEvent e;
  e.t_ns = t_ns;
  e.kind = kind;
  e.from_mode = from_mode;
  e.to_mode = to_mode;
  e.what = what;
  e.detail = detail;
  e.plan_id = plan.plan_id;
  e.t_apply_ns = plan.t_apply_ns;
  e.solve_ms = plan.solve_ms;
  e.iterations = plan.iterations;
  e.pad = pad;
  return e;
}

const char* MvmEventKindName(MvmEventKind k) {
  switch (k) {
    case MvmEventKind::kTransition: return "transition";
    case MvmEventKind::kPlanRequested: return "plan_requested";
    case MvmEventKind::kPlanApplied: return "plan_applied";
    case MvmEventKind::kPlanFailed: return "plan_failed";
    case MvmEventKind::kPlanDiscarded: return "plan_discarded";
    case MvmEventKind::kEmergency: return "emergency";
    case MvmEventKind::kEngineFailure: return "engine_failure";
    case MvmEventKind::kPadStatus: return "pad_status";
    case MvmEventKind::kRetarget: return "retarget";
    case MvmEventKind::kInfeasible: return "infeasible";
    case MvmEventKind::kBraking: return "braking";
    case MvmEventKind::kTouchdownGate: return "touchdown_gate";
  }
  return "?";
}

std::string CsvHeader() {
  std::string h;
  for (const char* c : kColumns) {
    if (!h.empty()) h.push_back(',');
    h += c;
  }
  return h;
}

void AppendCsvRow(const FlightLogRow& r, std::string& out) {
  Num(NsToSeconds(r.t_ns), out);
  Int(r.step, out);
  Int(r.mode, out);
  Int(r.phase, out);
  Int(r.engine_request, out);
  Int(r.engine_state, out);
  V3(r.r_I_m, out);
  V3(r.v_I_mps, out);
  Num(r.mass_kg, out);
  Num(r.tilt_rad * kRadToDeg, out);
  V3(r.r_ref_I_m, out);
  V3(r.v_ref_I_mps, out);
  V3(r.a_ref_I_mps2, out);
  V3(r.err_r_I_m, out);
  V3(r.err_v_I_mps, out);
  Num(r.err_r_I_m.norm(), out);
  Num(r.err_v_I_mps.norm(), out);
  Num(r.thrust_cmd_N, out);
  Num(r.vane_pitch_rad * kRadToDeg, out);
  Num(r.vane_yaw_rad * kRadToDeg, out);
  Num(r.vane_roll_rad * kRadToDeg, out);
  V3(r.force_des_I_N, out);
  Num(r.tilt_cmd_rad * kRadToDeg, out);
  Int(r.saturated, out);
  Int(r.pad_reachable, out);
  Int(r.landing_pad, out);
  Int(r.active_plan_id, out);
  Num(r.plan_time_s, out);
  Int(r.outstanding_plan_id, out);
  Int(static_cast<int>(r.solver_event), out);
  Int(r.solver_event_plan_id, out);
  Int(r.last_solve_iterations, out);
  Int(r.events_total, out);
  out.back() = '\n';
}

CsvLogWriter::CsvLogWriter(std::ostream& os) : os_(os) {
  os_ << CsvHeader() << '\n';
  buf_.reserve(1024);
}

void CsvLogWriter::Write(const FlightLogRow& row) {
  buf_.clear();
  AppendCsvRow(row, buf_);
  os_ << buf_;
}

std::string EventsCsvHeader() {
  return "t {s},kind {-},from_mode {-},to_mode {-},what {-},detail {-},plan {-},t_apply {s},"
         "value {m},iterations {-},pad {-}";
}

void AppendEventCsv(const MvmEvent& e, std::string& out) {
  Num(NsToSeconds(e.t_ns), out);
  out += MvmEventKindName(e.kind);
  out.push_back(',');
  Int(e.from_mode, out);
  Int(e.to_mode, out);
  out += e.what;
  out.push_back(',');
  out += e.detail;
  out.push_back(',');
  Int(e.plan_id, out);
  Num(NsToSeconds(e.t_apply_ns), out);
  if (std::isnan(e.value_m)) {
    out.push_back(',');  // no distance for this event: empty, not 0
  } else {
    Num(e.value_m, out);
  }
  Int(e.iterations, out);
  Int(e.pad, out);
  out.back() = '\n';
}

}  // namespace fsvf::fsw
