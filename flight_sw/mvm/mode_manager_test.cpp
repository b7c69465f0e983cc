// The mode manager's guards and actions (the transition table itself: mode_selector_test).
#include "flight_sw/mvm/mode_manager.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

using namespace fsvf;
using namespace fsvf::mvm;

namespace {

ModeManagerParams Params() {
  ModeManagerParams p;
  p.engine_start_time_ns = kNsPerSecond;
  p.startup_timeout_ns = 10 * kNsPerSecond;
  p.idle_time_ns = 5 * kNsPerSecond;
  p.takeoff_end_altitude_m = 4.5;
  p.landing_start_altitude_m = 4.0;
  return p;
}

// One period as the flight software runs it: guards in order, each against the mode it finds.
void Period(ModeManager& m, const GuardInputs& in) {
  (void)m.BeginPeriod(in);
  for (const Signal s : kGuardOrder) {
    if (m.Holds(s, in)) (void)m.Apply(s, in.t_ns);
  }
}

// On the pad: start command, then the first plan with the engine running: takeoff guidance.
void ToTakeoff(ModeManager& m, GuardInputs& in) {
  in.on_ground = true;
  in.t_ns = kNsPerSecond;
  Period(m, in);
  in.engine_state = msg::EngineState::kRunning;
  in.first_plan_ready = true;
  in.t_ns += 10 * kNsPerMs;
  Period(m, in);
  REQUIRE(m.Current() == Mode::kTakeoff);
}

}  // namespace

TEST_CASE("Every signal has exactly one guard in the evaluation order", "[mode_manager]") {
  std::set<Signal> seen(kGuardOrder.begin(), kGuardOrder.end());
  CHECK(seen.size() == static_cast<std::size_t>(kSignalCount));
}

TEST_CASE("The start command is raised once, at engine_start_time", "[mode_manager]") {
  ModeManager m(Params());
  GuardInputs in;
  in.t_ns = kNsPerSecond - 1;
  CHECK_FALSE(m.Holds(Signal::kStartCommand, in));
  in.t_ns = kNsPerSecond;
  CHECK(m.Holds(Signal::kStartCommand, in));
  CHECK_FALSE(m.Holds(Signal::kStartCommand, in));
  const auto tr = m.Apply(Signal::kStartCommand, in.t_ns);
  REQUIRE(tr.has_value());
  CHECK(tr->event.to == Mode::kEngineStartup);
  CHECK(tr->effects.request_first_plan);
  CHECK(m.EngineRequest() == msg::EngineRequest::kStart);
}

TEST_CASE("Startup: first trajectory with the engine running, else the timeout", "[mode_manager]") {
  ModeManager m(Params());
  GuardInputs in;
  in.t_ns = kNsPerSecond;
  Period(m, in);
  REQUIRE(m.Current() == Mode::kEngineStartup);
  in.first_plan_ready = true;  // engine still starting
  in.t_ns = 2 * kNsPerSecond;
  CHECK_FALSE(m.Holds(Signal::kFirstTrajectoryReady, in));
  in.engine_state = msg::EngineState::kRunning;
  CHECK(m.Holds(Signal::kFirstTrajectoryReady, in));
  in.t_ns = 11 * kNsPerSecond;  // both hold: the trajectory wins, no timeout
  CHECK_FALSE(m.Holds(Signal::kStartupTimeout, in));
  in.first_plan_ready = false;
  CHECK(m.Holds(Signal::kStartupTimeout, in));
}

TEST_CASE("Touchdown is believed only after the vehicle has been airborne in guidance",
          "[mode_manager]") {
  ModeManager m(Params());
  GuardInputs in;
  ToTakeoff(m, in);
  CHECK_FALSE(m.Holds(Signal::kTouchdown, in));  // weight on the legs before lift-off
  in.on_ground = false;
  in.r_up_m = kAirborneHeight_m + 0.01;
  (void)m.BeginPeriod(in);
  in.on_ground = true;
  CHECK(m.Holds(Signal::kTouchdown, in));
}

TEST_CASE("A touchdown event latched at lift-off (a bounce in wind) is not a landing",
          "[mode_manager]") {
  // Seen in 10 m/s wind: the simulator latched a touchdown event on a bounce at lift-off; the
  // guard then fired as soon as the vehicle was 0.5 m up and the engine went to idle at 4.5 m.
  ModeManager m(Params());
  GuardInputs in;
  ToTakeoff(m, in);
  in.touchdown = true;  // the bounce: latched in every later frame
  in.on_ground = false;
  for (double h = 0.1; h < 4.4; h += 0.1) {
    in.t_ns += 10 * kNsPerMs;
    in.r_up_m = h;
    Period(m, in);
    REQUIRE(m.Current() == Mode::kTakeoff);
  }
  CHECK_FALSE(m.Holds(Signal::kTouchdown, in));
  in.on_ground = true;  // the real landing: weight on the legs
  CHECK(m.Holds(Signal::kTouchdown, in));
}

TEST_CASE("An engine failure is reported once and raised in every mode but engine off",
          "[mode_manager]") {
  ModeManager m(Params());
  GuardInputs in;
  in.engine_state = msg::EngineState::kFailed;
  CHECK_FALSE(m.BeginPeriod(in).first_engine_failure);  // engine off: nothing to fail
  CHECK_FALSE(m.Holds(Signal::kEngineFailure, in));
  in.engine_state = msg::EngineState::kOff;
  in.t_ns = kNsPerSecond;
  Period(m, in);
  REQUIRE(m.Current() == Mode::kEngineStartup);
  in.engine_state = msg::EngineState::kFailed;
  CHECK(m.BeginPeriod(in).first_engine_failure);
  CHECK(m.Holds(Signal::kEngineFailure, in));
  CHECK_FALSE(m.BeginPeriod(in).first_engine_failure);
  const auto tr = m.Apply(Signal::kEngineFailure, in.t_ns);
  REQUIRE(tr.has_value());
  CHECK(tr->event.to == Mode::kEngineOff);
  CHECK(m.EngineRequest() == msg::EngineRequest::kShutdown);
}

TEST_CASE("Each action's effects", "[mode_manager]") {
  CHECK(EffectsOf(Action::kStartEngine).engine_request == msg::EngineRequest::kStart);
  CHECK(EffectsOf(Action::kShutdownEngine).engine_request == msg::EngineRequest::kShutdown);
  CHECK(EffectsOf(Action::kBeginOptimal).anchor_first_plan);
  CHECK(EffectsOf(Action::kEmergencyLanding).emergency_landing);
  for (const Action a : {Action::kNone, Action::kBeginTakeoff, Action::kBeginLanding, Action::kEnterIdle}) {
    const ActionEffects e = EffectsOf(a);
    CHECK_FALSE(e.engine_request.has_value());
    CHECK_FALSE((e.request_first_plan || e.anchor_first_plan || e.emergency_landing));
  }
}

TEST_CASE("Braking hand-over: brake_now begins landing guidance high above the landing altitude",
          "[mode_manager]") {
  ModeManager m(Params());
  GuardInputs in;
  ToTakeoff(m, in);
  in.on_ground = false;
  in.r_up_m = 10.0;
  in.t_ns += 10 * kNsPerMs;
  Period(m, in);
  REQUIRE(m.Current() == Mode::kOptimal);
  // A descent plan at 40 m, far from its end: no landing guidance without brake_now ...
  in.r_up_m = 40.0;
  in.descent_plan_active = true;
  in.plan_end_ns = in.t_ns + 20 * kNsPerSecond;
  in.t_ns += 10 * kNsPerMs;
  CHECK_FALSE(m.Holds(Signal::kLandingAltitudeReached, in));
  Period(m, in);
  CHECK(m.Current() == Mode::kOptimal);
  // ... and with it (a thrust loss that full braking cannot stop above the landing box), at once.
  in.brake_now = true;
  CHECK(m.Holds(Signal::kLandingAltitudeReached, in));
  in.t_ns += 10 * kNsPerMs;
  Period(m, in);
  CHECK(m.Current() == Mode::kLanding);
  // brake_now never acts outside a descent plan flown by optimal guidance.
  ModeManager climb(Params());
  GuardInputs c;
  ToTakeoff(climb, c);
  c.brake_now = true;
  c.descent_plan_active = true;
  CHECK_FALSE(climb.Holds(Signal::kLandingAltitudeReached, c));  // still in takeoff guidance
}
