#pragma once
// Flight log: one row per G&C period (mode, references, commands, tracking error, solver events) and
// the MVM event list (mode transitions, plan requests and results). CSV with header `name {unit}`,
// time first (PlotJuggler, MATLAB readtable, pandas).
#include <cstdint>
#include <limits>
#include <iosfwd>
#include <string>

#include "common/math/types.hpp"
#include "common/time/time.hpp"

namespace fsvf::fsw {

/// What happened to plans in this period (the most significant one if several).
enum class SolverEvent : std::uint8_t {
  kNone = 0,
  kRequested = 1,   ///< a plan request was issued
  kApplied = 2,     ///< a plan became the active one
  kFailed = 3,      ///< a solve came back failed (or the mission forced a failure)
  kDiscarded = 4,   ///< a result arrived too late or for a cancelled request
};
[[nodiscard]] const char* SolverEventName(SolverEvent e);

struct FlightLogRow {
  TimeNs t_ns = 0;
  std::uint32_t step = 0;
  std::int8_t mode = -1;
  std::uint8_t phase = 0;            ///< 0 ascent, 1 descent
  std::uint8_t engine_request = 0;   ///< msg::EngineRequest
  std::uint8_t engine_state = 0;     ///< msg::EngineState of the frame
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  double mass_kg = 0;
  double tilt_rad = 0;
  Vec3 r_ref_I_m = Vec3::Zero();
  Vec3 v_ref_I_mps = Vec3::Zero();
  Vec3 a_ref_I_mps2 = Vec3::Zero();
  Vec3 err_r_I_m = Vec3::Zero();     ///< nav - reference
  Vec3 err_v_I_mps = Vec3::Zero();
  double thrust_cmd_N = 0;
  double vane_pitch_rad = 0;
  double vane_yaw_rad = 0;
  double vane_roll_rad = 0;
  Vec3 force_des_I_N = Vec3::Zero();
  double tilt_cmd_rad = 0;
  std::uint8_t saturated = 0;
  std::uint8_t pad_reachable = 1;
  std::int16_t landing_pad = 0;       ///< index into the mission's pads
  std::uint32_t active_plan_id = 0;   ///< 0: none
  double plan_time_s = 0;             ///< time along the active plan
  std::uint32_t outstanding_plan_id = 0;
  SolverEvent solver_event = SolverEvent::kNone;
  std::uint32_t solver_event_plan_id = 0;
  std::int32_t last_solve_iterations = 0;  ///< of the last applied plan (its wall-clock time: summary.json)
  std::uint32_t events_total = 0;     ///< MvmEvents so far
};

enum class MvmEventKind : std::uint8_t {
  kTransition,
  kPlanRequested,
  kPlanApplied,
  kPlanFailed,
  kPlanDiscarded,
  kEmergency,
  kEngineFailure,
  kPadStatus,      ///< a descent plan reached the pad or not (what: reached/unreachable, value: miss [m])
  kRetarget,       ///< a retarget command (what: accepted/rejected/divert_done, detail: reason)
  kInfeasible,     ///< declared infeasibility (what: reason, detail: safe action)
  kBraking,        ///< descent handed to landing guidance after a thrust loss (what: handover, value: drop [m])
  kTouchdownGate,  ///< the touchdown gate stopped (what: hold) or resumed (what: resume) the descent (value: height [m])
};
[[nodiscard]] const char* MvmEventKindName(MvmEventKind k);

/// One MVM event. Strings are static (no allocation in the cyclic path).
struct MvmEvent {
  TimeNs t_ns = 0;
  MvmEventKind kind = MvmEventKind::kTransition;
  std::int8_t from_mode = -1;   ///< transitions
  std::int8_t to_mode = -1;
  const char* what = "";        ///< signal name, plan reason, status name
  const char* detail = "";      ///< action name, phase, ...
  std::uint32_t plan_id = 0;
  TimeNs t_apply_ns = 0;
  /// A distance [m]: the height at a touchdown-gate hold/resume, the braking drop at a hand-over, the
  /// distance of a retarget's pad, a min-error plan's miss; NaN (empty in events.csv) for the others.
  double value_m = std::numeric_limits<double>::quiet_NaN();
  /// Plan results: the solve's wall-clock time. summary.json only, never events.csv (a host figure:
  /// the CSV logs of a rerun are byte-identical).
  double solve_ms = 0;
  std::int32_t iterations = 0;
  std::int16_t pad = -1;        ///< landing pad (emergency, plans)
};

/// The plan fields of a plan event (requested, applied, failed, discarded).
struct MvmEventPlan {
  std::uint32_t plan_id = 0;
  TimeNs t_apply_ns = 0;
  double solve_ms = 0;          ///< MvmEvent::solve_ms
  std::int32_t iterations = 0;
};

/// The one way to build an MvmEvent (the strings must be static).
[[nodiscard]] MvmEvent MakeMvmEvent(TimeNs t_ns, MvmEventKind kind, std::int8_t from_mode,
                                    std::int8_t to_mode, const char* what, const char* detail = "",
                                    std::int16_t pad = -1, const MvmEventPlan& plan = {});

/// CSV header line (no newline): "t {s},step {-},mode {-},..."
[[nodiscard]] std::string CsvHeader();
/// Appends one row (with '\n') to `out`; fixed formatting, locale-independent.
void AppendCsvRow(const FlightLogRow& row, std::string& out);
/// Streams header + rows.
class CsvLogWriter {
 public:
  explicit CsvLogWriter(std::ostream& os);
  void Write(const FlightLogRow& row);

 private:
  std::ostream& os_;
  std::string buf_;
};

/// One line per event: "t_s,kind,from,to,what,detail,plan_id,t_apply_s,value,iterations,pad".
[[nodiscard]] std::string EventsCsvHeader();
void AppendEventCsv(const MvmEvent& e, std::string& out);

}  // namespace fsvf::fsw
