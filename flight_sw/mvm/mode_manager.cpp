#include "flight_sw/mvm/mode_manager.hpp"

namespace fsvf::mvm {
namespace {

bool InGuidance(Mode m) { return m == Mode::kTakeoff || m == Mode::kOptimal || m == Mode::kLanding; }

bool EngineFailed(const GuardInputs& in, Mode period_start_mode) {
  return in.engine_state == msg::EngineState::kFailed && period_start_mode != Mode::kEngineOff;
}

}  // namespace

ActionEffects EffectsOf(Action action) {
  ActionEffects e;
  switch (action) {
    case Action::kNone:
    case Action::kBeginTakeoff:
    case Action::kBeginLanding:
    case Action::kEnterIdle:
      break;
    case Action::kStartEngine:
      e.engine_request = msg::EngineRequest::kStart;
      e.request_first_plan = true;
      break;
    case Action::kBeginOptimal:
      e.anchor_first_plan = true;
      break;
    case Action::kEmergencyLanding:
      e.emergency_landing = true;
      break;
    case Action::kSafeLanding:
      e.safe_landing = true;
      break;
    case Action::kShutdownEngine:
      e.engine_request = msg::EngineRequest::kShutdown;
      break;
  }
  return e;
}

PeriodStart ModeManager::BeginPeriod(const GuardInputs& in) {
  period_start_mode_ = selector_.Current();
  if (InGuidance(period_start_mode_) && !in.on_ground &&
      in.r_up_m > in.takeoff_pad_up_m + kAirborneHeight_m) {
    // A touchdown event the simulator (or the legs) latched before this instant belongs to the
    // lift-off (a bounce while the thrust margin crossed zero in wind), not to a landing.
    if (!airborne_seen_) stale_touchdown_ = in.touchdown;
    airborne_seen_ = true;
  }
  PeriodStart out;
  if (params_.inject_solver_failure && !injection_done_ && in.t_ns >= params_.inject_solver_failure_ns &&
      period_start_mode_ == Mode::kOptimal) {
    injection_done_ = true;
    out.injected_failure = true;
  }
  if (EngineFailed(in, period_start_mode_) && !engine_failure_seen_) {
    engine_failure_seen_ = true;
    out.first_engine_failure = true;
  }
  return out;
}

bool ModeManager::Holds(Signal signal, const GuardInputs& in) {
  const Mode m = selector_.Current();
  const TimeNs t = in.t_ns;
  switch (signal) {
    case Signal::kEngineFailure:
      return EngineFailed(in, period_start_mode_);
    case Signal::kStartCommand:
      if (start_issued_ || t < params_.engine_start_time_ns) return false;
      start_issued_ = true;
      return true;
    case Signal::kShutdownCommand:
      if (!params_.has_shutdown_command || shutdown_issued_ || t < params_.shutdown_command_ns) return false;
      shutdown_issued_ = true;
      return true;
    case Signal::kFirstTrajectoryReady:
      return m == Mode::kEngineStartup && in.first_plan_ready &&
             in.engine_state == msg::EngineState::kRunning;
    case Signal::kStartupTimeout:
      return m == Mode::kEngineStartup &&
             !(in.first_plan_ready && in.engine_state == msg::EngineState::kRunning) &&
             t - selector_.ModeEntryTime() >= params_.startup_timeout_ns;
    case Signal::kTakeoffAltitudeReached:
      return m == Mode::kTakeoff && in.r_up_m >= in.takeoff_pad_up_m + params_.takeoff_end_altitude_m;
    case Signal::kSolverFailure:
      return in.solver_failure;
    case Signal::kLandingAltitudeReached: {
      if (m != Mode::kOptimal || !in.descent_plan_active) return false;
      const double h_m = in.r_up_m - in.landing_pad_up_m;
      // brake_now: the plan can no longer be braked to its end box (a thrust loss): land now.
      return h_m <= params_.landing_start_altitude_m || t >= in.plan_end_ns || in.brake_now;
    }
    case Signal::kTouchdown:
      // Only believed once the vehicle has been airborne (not the weight on the legs before takeoff).
      // The latched event counts only if it was raised after the vehicle became airborne.
      return airborne_seen_ && ((in.touchdown && !stale_touchdown_) || in.on_ground);
    case Signal::kIdleTimeout:
      return m == Mode::kIdle && t - selector_.ModeEntryTime() >= params_.idle_time_ns;
    case Signal::kInfeasibleLand:
      return in.infeasible_land;
    case Signal::kInfeasibleTerminate:
      return in.infeasible_terminate;
  }
  return false;
}

std::optional<ModeTransition> ModeManager::Apply(Signal signal, TimeNs t_ns) {
  const std::optional<TransitionEvent> tr = selector_.Apply(signal, t_ns);
  if (!tr) return std::nullopt;
  ModeTransition out{*tr, EffectsOf(tr->action)};
  if (out.effects.engine_request) engine_request_ = *out.effects.engine_request;
  return out;
}

}  // namespace fsvf::mvm
