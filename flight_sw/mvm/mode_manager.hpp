#pragma once
// Mode manager: the guards (signal conditions) and actions of the flight mode selector, beside its
// transition table (mode_selector.hpp). Pure: the inputs of a guard are explicit (GuardInputs), the
// one-shot commands and latches are the state, time is an input; no allocation, no exceptions.
//
// Use per G&C period (FlightSoftware::Step):
//   manager.BeginPeriod(inputs);                       // latches; forced failure, engine failure
//   for (Signal s : kGuardOrder)                       // fixed order, each against the mode it finds
//     if (manager.Holds(s, inputs_now))                // inputs rebuilt: an action may change them
//       if (auto tr = manager.Apply(s, t)) perform tr->effects;
#include <array>
#include <optional>

#include "common/msg/messages.hpp"
#include "common/time/time.hpp"
#include "flight_sw/mvm/mode_selector.hpp"

namespace fsvf::mvm {

struct ModeManagerParams {
  TimeNs engine_start_time_ns = 0;      ///< start command (mode -1 -> 0)
  bool has_shutdown_command = false;
  TimeNs shutdown_command_ns = 0;
  TimeNs startup_timeout_ns = 0;        ///< no flyable first plan by then: idle
  TimeNs idle_time_ns = 0;              ///< idle -> engine off
  double takeoff_end_altitude_m = 0;    ///< above the takeoff pad: takeoff -> optimal guidance
  double landing_start_altitude_m = 0;  ///< above the landing pad: descent plan -> landing guidance
  bool inject_solver_failure = false;   ///< test missions: forced solver failure in optimal guidance
  TimeNs inject_solver_failure_ns = 0;
};

/// Height above the takeoff pad (off the legs, in guidance) after which a touchdown is believed.
inline constexpr double kAirborneHeight_m = 0.5;

/// What the guards read on this frame.
struct GuardInputs {
  TimeNs t_ns = 0;
  msg::EngineState engine_state = msg::EngineState::kOff;
  bool on_ground = false;            ///< frame: weight on the legs
  bool touchdown = false;            ///< frame: touchdown event
  double r_up_m = 0;                 ///< navigation altitude (r_I_m.x, Up)
  double takeoff_pad_up_m = 0;
  double landing_pad_up_m = 0;
  bool first_plan_ready = false;     ///< the first plan has been applied (flown from mode 2 on)
  bool solver_failure = false;       ///< a solve failed in this period, or the forced failure
  bool descent_plan_active = false;  ///< a plan of the descent phase is being flown
  TimeNs plan_end_ns = 0;            ///< its end (valid if descent_plan_active)
  bool brake_now = false;            ///< a thrust loss: full braking cannot reach the landing box
  bool infeasible_land = false;      ///< declared: thrust below weight, fuel short, cannot brake
  bool infeasible_terminate = false; ///< declared: minimum thrust above weight
};

/// What the start of a period found (the caller logs them as events).
struct PeriodStart {
  bool injected_failure = false;      ///< the mission's forced solver failure happens now
  bool first_engine_failure = false;  ///< the engine reports kFailed for the first time
};

/// What the flight software does for an action of the table.
struct ActionEffects {
  std::optional<msg::EngineRequest> engine_request;  ///< latched engine request (start, shutdown)
  bool request_first_plan = false;  ///< kStartEngine: ask for the first plan
  bool anchor_first_plan = false;   ///< kBeginOptimal: the first plan starts now
  bool emergency_landing = false;   ///< kEmergencyLanding: closest abort pad, no more plans
  bool safe_landing = false;        ///< kSafeLanding: land where the vehicle is, no more plans
};
[[nodiscard]] ActionEffects EffectsOf(Action action);

struct ModeTransition {
  TransitionEvent event;
  ActionEffects effects;
};

/// The order in which the guards are evaluated in every period.
inline constexpr std::array<Signal, kSignalCount> kGuardOrder = {
    Signal::kEngineFailure,         Signal::kStartCommand,           Signal::kShutdownCommand,
    Signal::kInfeasibleTerminate,   Signal::kInfeasibleLand,         Signal::kFirstTrajectoryReady,
    Signal::kStartupTimeout,        Signal::kTakeoffAltitudeReached, Signal::kSolverFailure,
    Signal::kLandingAltitudeReached, Signal::kTouchdown,             Signal::kIdleTimeout,
};

class ModeManager {
 public:
  explicit ModeManager(const ModeManagerParams& params) : params_(params) {}

  /// Start of a period, against the mode at its start: latches "airborne", reports the forced
  /// solver failure (once, in optimal guidance) and the first engine failure.
  PeriodStart BeginPeriod(const GuardInputs& in);
  /// The guard of `signal` on `in` against the current mode; the one-shot commands latch here.
  [[nodiscard]] bool Holds(Signal signal, const GuardInputs& in);
  /// Feeds a signal that holds to the table; the transition and what to do for its action.
  std::optional<ModeTransition> Apply(Signal signal, TimeNs t_ns);

  [[nodiscard]] Mode Current() const { return selector_.Current(); }
  [[nodiscard]] TimeNs ModeEntryTime() const { return selector_.ModeEntryTime(); }
  /// The last engine request of an action (start, shutdown); kNone before any.
  [[nodiscard]] msg::EngineRequest EngineRequest() const { return engine_request_; }

 private:
  ModeManagerParams params_;
  ModeSelector selector_;
  Mode period_start_mode_ = Mode::kEngineOff;
  bool start_issued_ = false;
  bool shutdown_issued_ = false;
  bool airborne_seen_ = false;
  bool stale_touchdown_ = false;   // the frame's touchdown event was already set when airborne_seen_ rose
  bool engine_failure_seen_ = false;
  bool injection_done_ = false;
  msg::EngineRequest engine_request_ = msg::EngineRequest::kNone;
};

}  // namespace fsvf::mvm
