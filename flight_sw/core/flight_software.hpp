#pragma once
// The flight software of one G&C period: read the frame -> MVM (mode manager: guards, transitions,
// actions; target manager) -> guidance (takeoff, optimal plan resampled by guidance::Sample, landing)
// -> control (LQR + allocation) -> flight log row.
//
// Pure and deterministic: time comes from the sensor frames, plans come in through OfferPlanResult
// and are switched in exactly at their t_apply. Step() never blocks, never throws and does not
// allocate after construction (events are appended to a vector reserved at construction; when it is
// full further events are counted, not stored). OfferPlanResult() moves the plan's vectors in (no copy);
// the previous plan's storage is released there, not in Step().
//
// Who solves: the executive's solver thread (real time), or the FES/lockstep runner synchronously:
//   while (fsw.WaitingForPlanAt(frame.t_ns)) { solve fsw.TakePlanRequest() (if any), OfferPlanResult }
//   cmd = fsw.Step(frame);
#include <cstdint>
#include <optional>
#include <vector>

#include "common/msg/messages.hpp"
#include "common/params/vehicle_params.hpp"
#include "common/time/time.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/control/controller.hpp"
#include "flight_sw/core/flight_log.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"
#include "flight_sw/guidance/planner/plan_types.hpp"
#include "flight_sw/guidance/takeoff_landing/takeoff_landing.hpp"
#include "flight_sw/mvm/feasibility_monitor.hpp"
#include "flight_sw/mvm/mode_manager.hpp"
#include "flight_sw/mvm/mode_selector.hpp"
#include "flight_sw/mvm/target_manager.hpp"

namespace fsvf::fsw {

/// Counters of off-nominal events (never exceptions in the cyclic path).
struct FlightSwCounters {
  std::uint64_t steps = 0;
  std::uint64_t plans_requested = 0;
  std::uint64_t plans_applied = 0;
  std::uint64_t plans_failed = 0;
  std::uint64_t plans_discarded = 0;     ///< late, stale id, or after an emergency
  std::uint64_t requests_overwritten = 0;  ///< a request replaced before anyone took it
  std::uint64_t events_dropped = 0;      ///< event vector full
  std::uint64_t non_monotonic_frames = 0;
  std::uint64_t retargets_accepted = 0;  ///< in landing guidance: flown as a divert
  std::uint64_t retargets_rejected = 0;  ///< in landing guidance: too low, too far, fuel, emergency
  std::uint64_t diverts = 0;             ///< landing diverts begun (accepted retargets, late replans)
  std::uint64_t braking_handovers = 0;   ///< descents handed to landing guidance after a thrust loss
  std::uint64_t touchdown_gate_holds = 0;  ///< descents stopped near the pad while the vehicle was pushed
};

class FlightSoftware {
 public:
  static constexpr std::size_t kEventCapacity = 4096;

  /// Throws ConfigError / std::invalid_argument on bad parameters (start-up only).
  FlightSoftware(const VehicleParams& design_model, const FlightSwParams& params);

  /// One G&C period; never blocks, never throws; no heap allocation after construction.
  [[nodiscard]] msg::ActuatorCommand Step(const msg::SensorFrame& frame) noexcept;

  /// At most one outstanding request; the executive (or the FES) takes it, solves it, offers the result.
  [[nodiscard]] std::optional<guidance::PlanRequest> TakePlanRequest();
  /// Applied at its t_apply_ns (the core switches exactly there). Results for another id are dropped.
  void OfferPlanResult(guidance::PlanResult&& result);
  /// True if a plan due at/before t is outstanding and no result has been offered for it yet.
  [[nodiscard]] bool WaitingForPlanAt(TimeNs t_ns) const;

  [[nodiscard]] const FlightLogRow& LastLog() const { return log_; }
  [[nodiscard]] const std::vector<MvmEvent>& Events() const { return events_; }
  [[nodiscard]] const FlightSwCounters& Counters() const { return counters_; }
  [[nodiscard]] mvm::Mode Mode() const { return modes_.Current(); }
  [[nodiscard]] const mvm::TargetManager& Targets() const { return targets_; }
  /// The plan being flown (empty trajectory if none) and its start time.
  [[nodiscard]] const guidance::Trajectory& ActivePlan() const { return active_.result.trajectory; }
  [[nodiscard]] TimeNs ActivePlanStart() const { return active_.t0_ns; }
  [[nodiscard]] const FlightSwParams& Params() const { return params_; }
  /// The declared infeasibility (kNone if none).
  [[nodiscard]] mvm::Declared DeclaredInfeasibility() const { return declared_; }

 private:
  struct Outstanding {
    bool active = false;
    std::uint32_t id = 0;
    TimeNs t_request_ns = 0;
    mvm::PlanSpec spec;
  };
  struct Plan {
    bool valid = false;
    std::uint32_t id = 0;
    TimeNs t0_ns = 0;
    mvm::PlanSpec spec;
    guidance::SolveResult result;
  };

  /// Guidance of the current mode: a reference to track (modes 1-3) or an open-loop command.
  struct ModeGuidance {
    bool controlled = false;
    gnc::PositionReference ref;
    double thrust_cmd_N = 0.0;  ///< open loop (modes -1, 0, 4)
    msg::EngineRequest engine = msg::EngineRequest::kNone;
    double plan_time_s = 0.0;   ///< time along the active plan (mode 2)
    /// Height above the landing pad while landing guidance flies (mode 3), null otherwise: the
    /// controller's touchdown attitude phase (tilt capped near the pad) needs it.
    std::optional<double> height_above_pad_m;
  };

  // The steps of Step(), in order.
  gnc::EngineLimits ReadFrame(const msg::SensorFrame& f);
  void HandleDueResult(TimeNs t_ns);
  void RunModeLogic(const msg::SensorFrame& f);
  [[nodiscard]] ModeGuidance Guide(mvm::Mode mode, const msg::SensorFrame& f,
                                   const gnc::EngineLimits& lim) const;
  void Replan(TimeNs t_ns);
  void MonitorFeasibility(const msg::SensorFrame& f);
  /// A thrust loss the descent plan in use was not made for: true when braking at full thrust can
  /// no longer reach landing guidance's start (landing.start_altitude_m at landing.descent_rate_mps).
  void CheckBrakingHandover(const msg::SensorFrame& f);
  [[nodiscard]] bool ThrustLossReported() const;
  /// The design engine's braking response, its spool rate scaled with a uniformly scaled range.
  [[nodiscard]] mvm::BrakingModel BrakingModelNow() const;
  /// The end of the plan being flown (active_ valid, non-empty trajectory).
  [[nodiscard]] TimeNs ActivePlanEnd_ns() const;
  /// safe_action: the event's words when they differ from the declaration's default (SafeAction).
  void Declare(mvm::Declared why, TimeNs t_ns, const char* safe_action = nullptr);
  void UpdateLanding(TimeNs t_ns);
  void LogPadStatus(mvm::PadStatus status, TimeNs t_ns);
  void WriteLog(const msg::SensorFrame& f, const msg::ActuatorCommand& cmd, const ModeGuidance& g,
                const control::ControlOutput& out);

  [[nodiscard]] mvm::GuardInputs GuardInputsOf(const msg::SensorFrame& f) const;
  void Perform(const mvm::ActionEffects& effects, TimeNs t_ns);
  void Issue(const mvm::PlanSpec& spec, TimeNs t_ns);
  void Event(const MvmEvent& e);
  [[nodiscard]] std::int8_t ModeCode() const;
  [[nodiscard]] std::int16_t LandingPad() const;

  VehicleParams vehicle_;
  FlightSwParams params_;
  control::Controller controller_;
  mvm::ModeManager modes_;
  mvm::TargetManager targets_;
  mvm::FeasibilityMonitor monitor_;
  mvm::Declared declared_ = mvm::Declared::kNone;
  guidance::TakeoffParams takeoff_;
  guidance::LandingParams landing_;

  // Plans: the request not yet taken, the one being solved, the result waiting for t_apply, the plan flown.
  std::optional<guidance::PlanRequest> outbox_;
  Outstanding outstanding_;
  bool have_result_ = false;
  guidance::PlanResult result_;
  Plan active_;
  Plan retired_;  // previous plan, kept so that its memory is released outside Step()
  std::uint32_t next_id_ = 0;
  int first_plan_retries_left_ = 0;
  bool first_plan_ready_ = false;
  bool solver_failure_ = false;   // raised this period (failed result or injection)
  bool abort_to_pad_ = false;     // the descent target is beyond range: emergency landing (Replan)
  bool brake_now_ = false;        // hand the descent to landing guidance now (CheckBrakingHandover)
  double brake_drop_m_ = 0.0;     // the braking drop that raised brake_now_ (event value)
  TimeNs thrust_loss_since_ns_ = -1;  // first frame reporting a thrust loss (cannot_brake window)
  bool gate_holding_ = false;     // the controller's touchdown gate held the descent last period
  bool braking_descent_ = false;  // landing guidance flies the braking profile (hand-over, cannot_brake)

  gnc::NavState nav_;
  gnc::EngineLimits limits_;
  TimeNs last_t_ns_ = 0;
  bool controlled_last_step_ = false;  // the last period's command came from the controller

  FlightLogRow log_;
  std::vector<MvmEvent> events_;
  FlightSwCounters counters_;
};

}  // namespace fsvf::fsw
