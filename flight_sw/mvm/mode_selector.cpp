#include "flight_sw/mvm/mode_selector.hpp"

namespace fsvf::mvm {
namespace {

using M = Mode;
using S = Signal;
using A = Action;
using D = Disposition;

constexpr TableEntry Go(Mode next, Action action, const char* why) {
  return {D::kTransition, next, action, why};
}
constexpr TableEntry Ignore(const char* why) { return {D::kIgnored, M::kEngineOff, A::kNone, why}; }

// The flight mode logic of the reference, one row per (mode, signal). Edit here only.
constexpr std::array<ModeRow, kModeRowCount> kRows = {{
    // -1 engine off: waits for the start command.
    {M::kEngineOff, S::kStartCommand, Go(M::kEngineStartup, A::kStartEngine, "engine start")},
    {M::kEngineOff, S::kFirstTrajectoryReady, Ignore("engine not started")},
    {M::kEngineOff, S::kStartupTimeout, Ignore("no startup in progress")},
    {M::kEngineOff, S::kTakeoffAltitudeReached, Ignore("on the ground")},
    {M::kEngineOff, S::kLandingAltitudeReached, Ignore("on the ground")},
    {M::kEngineOff, S::kTouchdown, Ignore("already on the ground")},
    {M::kEngineOff, S::kIdleTimeout, Ignore("not idling")},
    {M::kEngineOff, S::kShutdownCommand, Ignore("already off")},
    {M::kEngineOff, S::kSolverFailure, Ignore("no plan in use")},
    {M::kEngineOff, S::kEngineFailure, Ignore("already off")},
    {M::kEngineOff, S::kInfeasibleLand, Ignore("on the ground, engine off")},
    {M::kEngineOff, S::kInfeasibleTerminate, Ignore("engine already off")},
    // 0 engine startup: first plan solved during warm-up; no plan by the timeout -> idle, never fly.
    {M::kEngineStartup, S::kStartCommand, Ignore("already starting")},
    {M::kEngineStartup, S::kFirstTrajectoryReady, Go(M::kTakeoff, A::kBeginTakeoff, "takeoff")},
    {M::kEngineStartup, S::kStartupTimeout, Go(M::kIdle, A::kEnterIdle, "no first plan: idle")},
    {M::kEngineStartup, S::kTakeoffAltitudeReached, Ignore("not flying")},
    {M::kEngineStartup, S::kLandingAltitudeReached, Ignore("not flying")},
    {M::kEngineStartup, S::kTouchdown, Ignore("on the pad")},
    {M::kEngineStartup, S::kIdleTimeout, Ignore("not idling")},
    {M::kEngineStartup, S::kShutdownCommand, Go(M::kEngineOff, A::kShutdownEngine, "abort start")},
    {M::kEngineStartup, S::kSolverFailure, Ignore("first plan retried until the timeout")},
    {M::kEngineStartup, S::kEngineFailure, Go(M::kEngineOff, A::kShutdownEngine, "start failed")},
    {M::kEngineStartup, S::kInfeasibleLand, Go(M::kIdle, A::kEnterIdle, "infeasible: never take off")},
    {M::kEngineStartup, S::kInfeasibleTerminate, Go(M::kEngineOff, A::kShutdownEngine, "infeasible: abort start")},
    // 1 takeoff guidance: vertical climb over the pad to the end altitude.
    {M::kTakeoff, S::kStartCommand, Ignore("already running")},
    {M::kTakeoff, S::kFirstTrajectoryReady, Ignore("plan already held")},
    {M::kTakeoff, S::kStartupTimeout, Ignore("startup finished")},
    {M::kTakeoff, S::kTakeoffAltitudeReached, Go(M::kOptimal, A::kBeginOptimal, "fly the plan")},
    {M::kTakeoff, S::kLandingAltitudeReached, Ignore("climbing")},
    {M::kTakeoff, S::kTouchdown, Ignore("legs still loaded during lift-off")},
    {M::kTakeoff, S::kIdleTimeout, Ignore("not idling")},
    {M::kTakeoff, S::kShutdownCommand, Ignore("no shutdown in flight")},
    {M::kTakeoff, S::kSolverFailure, Go(M::kLanding, A::kEmergencyLanding, "emergency landing")},
    {M::kTakeoff, S::kEngineFailure, Ignore("no recovery possible; logged")},
    {M::kTakeoff, S::kInfeasibleLand, Go(M::kLanding, A::kSafeLanding, "infeasible: land where it is")},
    {M::kTakeoff, S::kInfeasibleTerminate, Go(M::kEngineOff, A::kShutdownEngine, "infeasible: flight termination")},
    // 2 optimal guidance: plans from the target manager; solver failure -> closest abort pad.
    {M::kOptimal, S::kStartCommand, Ignore("already running")},
    {M::kOptimal, S::kFirstTrajectoryReady, Ignore("plan already held")},
    {M::kOptimal, S::kStartupTimeout, Ignore("startup finished")},
    {M::kOptimal, S::kTakeoffAltitudeReached, Ignore("takeoff finished")},
    {M::kOptimal, S::kLandingAltitudeReached, Go(M::kLanding, A::kBeginLanding, "landing")},
    {M::kOptimal, S::kTouchdown, Go(M::kIdle, A::kEnterIdle, "touchdown before landing mode")},
    {M::kOptimal, S::kIdleTimeout, Ignore("not idling")},
    {M::kOptimal, S::kShutdownCommand, Ignore("no shutdown in flight")},
    {M::kOptimal, S::kSolverFailure, Go(M::kLanding, A::kEmergencyLanding, "emergency landing")},
    {M::kOptimal, S::kEngineFailure, Ignore("no recovery possible; logged")},
    {M::kOptimal, S::kInfeasibleLand, Go(M::kLanding, A::kSafeLanding, "infeasible: land where it is")},
    {M::kOptimal, S::kInfeasibleTerminate, Go(M::kEngineOff, A::kShutdownEngine, "infeasible: flight termination")},
    // 3 landing guidance: hold the pad (or null lateral velocity), descend, touch down.
    {M::kLanding, S::kStartCommand, Ignore("already running")},
    {M::kLanding, S::kFirstTrajectoryReady, Ignore("no plans in landing")},
    {M::kLanding, S::kStartupTimeout, Ignore("startup finished")},
    {M::kLanding, S::kTakeoffAltitudeReached, Ignore("descending")},
    {M::kLanding, S::kLandingAltitudeReached, Ignore("already landing")},
    {M::kLanding, S::kTouchdown, Go(M::kIdle, A::kEnterIdle, "touchdown")},
    {M::kLanding, S::kIdleTimeout, Ignore("not idling")},
    {M::kLanding, S::kShutdownCommand, Ignore("no shutdown in flight")},
    {M::kLanding, S::kSolverFailure, Ignore("no solver used in landing")},
    {M::kLanding, S::kEngineFailure, Ignore("no recovery possible; logged")},
    {M::kLanding, S::kInfeasibleLand, Ignore("already landing (vertical from now on)")},
    {M::kLanding, S::kInfeasibleTerminate, Go(M::kEngineOff, A::kShutdownEngine, "infeasible: flight termination")},
    // 4 idle: on the pad, engine at minimum, until the idle time or a command.
    {M::kIdle, S::kStartCommand, Ignore("one flight per run")},
    {M::kIdle, S::kFirstTrajectoryReady, Ignore("no takeoff from idle")},
    {M::kIdle, S::kStartupTimeout, Ignore("startup finished")},
    {M::kIdle, S::kTakeoffAltitudeReached, Ignore("on the pad")},
    {M::kIdle, S::kLandingAltitudeReached, Ignore("on the pad")},
    {M::kIdle, S::kTouchdown, Ignore("already down")},
    {M::kIdle, S::kIdleTimeout, Go(M::kEngineOff, A::kShutdownEngine, "idle time over")},
    {M::kIdle, S::kShutdownCommand, Go(M::kEngineOff, A::kShutdownEngine, "shutdown command")},
    {M::kIdle, S::kSolverFailure, Ignore("no plan in use")},
    {M::kIdle, S::kEngineFailure, Go(M::kEngineOff, A::kShutdownEngine, "engine failed on pad")},
    {M::kIdle, S::kInfeasibleLand, Ignore("on the pad")},
    {M::kIdle, S::kInfeasibleTerminate, Go(M::kEngineOff, A::kShutdownEngine, "infeasible: engine off")},
}};

constexpr ModeTable BuildTable() {
  ModeTable t{};
  for (const ModeRow& row : kRows) {
    t[static_cast<std::size_t>(ModeIndex(row.mode))][static_cast<std::size_t>(row.signal)] =
        row.entry;
  }
  return t;
}

constexpr ModeTable kTable = BuildTable();

}  // namespace

const std::array<ModeRow, kModeRowCount>& GetModeRows() { return kRows; }
const ModeTable& GetModeTable() { return kTable; }

const TableEntry& Lookup(Mode mode, Signal signal) {
  return kTable[static_cast<std::size_t>(ModeIndex(mode))][static_cast<std::size_t>(signal)];
}

const char* ModeName(Mode m) {
  switch (m) {
    case Mode::kEngineOff: return "engine_off";
    case Mode::kEngineStartup: return "engine_startup";
    case Mode::kTakeoff: return "takeoff";
    case Mode::kOptimal: return "optimal";
    case Mode::kLanding: return "landing";
    case Mode::kIdle: return "idle";
  }
  return "?";
}

const char* SignalName(Signal s) {
  switch (s) {
    case Signal::kStartCommand: return "start_command";
    case Signal::kFirstTrajectoryReady: return "first_trajectory_ready";
    case Signal::kStartupTimeout: return "startup_timeout";
    case Signal::kTakeoffAltitudeReached: return "takeoff_altitude_reached";
    case Signal::kLandingAltitudeReached: return "landing_altitude_reached";
    case Signal::kTouchdown: return "touchdown";
    case Signal::kIdleTimeout: return "idle_timeout";
    case Signal::kShutdownCommand: return "shutdown_command";
    case Signal::kSolverFailure: return "solver_failure";
    case Signal::kEngineFailure: return "engine_failure";
    case Signal::kInfeasibleLand: return "infeasible_land";
    case Signal::kInfeasibleTerminate: return "infeasible_terminate";
  }
  return "?";
}

const char* ActionName(Action a) {
  switch (a) {
    case Action::kNone: return "none";
    case Action::kStartEngine: return "start_engine";
    case Action::kBeginTakeoff: return "begin_takeoff";
    case Action::kBeginOptimal: return "begin_optimal";
    case Action::kBeginLanding: return "begin_landing";
    case Action::kEmergencyLanding: return "emergency_landing";
    case Action::kEnterIdle: return "enter_idle";
    case Action::kShutdownEngine: return "shutdown_engine";
    case Action::kSafeLanding: return "safe_landing";
  }
  return "?";
}

std::optional<TransitionEvent> ModeSelector::Apply(Signal signal, TimeNs t_ns) {
  const TableEntry& e = Lookup(mode_, signal);
  if (e.disposition != Disposition::kTransition) return std::nullopt;
  TransitionEvent ev{t_ns, mode_, e.next, signal, e.action};
  mode_ = e.next;
  entry_t_ns_ = t_ns;
  return ev;
}

}  // namespace fsvf::mvm
