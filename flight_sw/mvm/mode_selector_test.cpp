#include "flight_sw/mvm/mode_selector.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <set>
#include <vector>

using namespace fsvf::mvm;

namespace {

std::set<int> ReachableFrom(Mode start) {
  std::set<int> seen{ModeIndex(start)};
  std::vector<Mode> todo{start};
  while (!todo.empty()) {
    const Mode m = todo.back();
    todo.pop_back();
    for (int s = 0; s < kSignalCount; ++s) {
      const TableEntry& e = Lookup(m, static_cast<Signal>(s));
      if (e.disposition == Disposition::kTransition && seen.insert(ModeIndex(e.next)).second) {
        todo.push_back(e.next);
      }
    }
  }
  return seen;
}

}  // namespace

TEST_CASE("Every (mode, signal) pair is written exactly once and none is undefined",
          "[mvm][mode_selector]") {
  std::array<std::array<int, kSignalCount>, kModeCount> count{};
  for (const ModeRow& row : GetModeRows()) {
    const int mi = ModeIndex(row.mode);
    const int si = static_cast<int>(row.signal);
    REQUIRE(mi >= 0);
    REQUIRE(mi < kModeCount);
    REQUIRE(si >= 0);
    REQUIRE(si < kSignalCount);
    ++count[static_cast<std::size_t>(mi)][static_cast<std::size_t>(si)];
  }
  for (int m = 0; m < kModeCount; ++m) {
    for (int s = 0; s < kSignalCount; ++s) {
      INFO(ModeName(ModeFromIndex(m)) << " x " << SignalName(static_cast<Signal>(s)));
      CHECK(count[static_cast<std::size_t>(m)][static_cast<std::size_t>(s)] == 1);
      const TableEntry& e = Lookup(ModeFromIndex(m), static_cast<Signal>(s));
      CHECK(e.disposition != Disposition::kUndefined);
      CHECK(std::string(e.why).size() > 0);
      if (e.disposition == Disposition::kIgnored) CHECK(e.action == Action::kNone);
      if (e.disposition == Disposition::kTransition) CHECK(e.next != ModeFromIndex(m));
    }
  }
}

TEST_CASE("Every mode is reachable from engine off and every mode can get back to engine off",
          "[mvm][mode_selector]") {
  CHECK(ReachableFrom(Mode::kEngineOff).size() == static_cast<std::size_t>(kModeCount));
  for (int m = 0; m < kModeCount; ++m) {
    INFO(ModeName(ModeFromIndex(m)));
    CHECK(ReachableFrom(ModeFromIndex(m)).count(ModeIndex(Mode::kEngineOff)) == 1);
  }
}

TEST_CASE("A startup timeout leads to idle, from which the vehicle can never take off",
          "[mvm][mode_selector]") {
  const TableEntry& e = Lookup(Mode::kEngineStartup, Signal::kStartupTimeout);
  REQUIRE(e.disposition == Disposition::kTransition);
  CHECK(e.next == Mode::kIdle);
  // Idle only leads to engine off, and engine off only to a new start (one flight per run is
  // enforced by the flight software raising start_command once).
  const std::set<int> from_idle_direct = [] {
    std::set<int> s;
    for (int i = 0; i < kSignalCount; ++i) {
      const TableEntry& x = Lookup(Mode::kIdle, static_cast<Signal>(i));
      if (x.disposition == Disposition::kTransition) s.insert(ModeIndex(x.next));
    }
    return s;
  }();
  CHECK(from_idle_direct == std::set<int>{ModeIndex(Mode::kEngineOff)});
  CHECK(Lookup(Mode::kIdle, Signal::kFirstTrajectoryReady).disposition == Disposition::kIgnored);
}

TEST_CASE("A solver failure in optimal guidance starts an emergency landing",
          "[mvm][mode_selector]") {
  const TableEntry& e = Lookup(Mode::kOptimal, Signal::kSolverFailure);
  REQUIRE(e.disposition == Disposition::kTransition);
  CHECK(e.next == Mode::kLanding);
  CHECK(e.action == Action::kEmergencyLanding);
}

TEST_CASE("Shutdown is refused in flight modes", "[mvm][mode_selector]") {
  for (Mode m : {Mode::kTakeoff, Mode::kOptimal, Mode::kLanding}) {
    CHECK(Lookup(m, Signal::kShutdownCommand).disposition == Disposition::kIgnored);
  }
}

TEST_CASE("The selector walks the nominal mission sequence and ignores out-of-order signals",
          "[mvm][mode_selector]") {
  ModeSelector sel;
  CHECK(sel.Current() == Mode::kEngineOff);
  CHECK_FALSE(sel.Apply(Signal::kTouchdown, 1).has_value());
  CHECK_FALSE(sel.Apply(Signal::kFirstTrajectoryReady, 2).has_value());
  CHECK(sel.Current() == Mode::kEngineOff);

  const struct {
    Signal s;
    Mode expect;
    Action action;
  } steps[] = {
      {Signal::kStartCommand, Mode::kEngineStartup, Action::kStartEngine},
      {Signal::kFirstTrajectoryReady, Mode::kTakeoff, Action::kBeginTakeoff},
      {Signal::kTakeoffAltitudeReached, Mode::kOptimal, Action::kBeginOptimal},
      {Signal::kLandingAltitudeReached, Mode::kLanding, Action::kBeginLanding},
      {Signal::kTouchdown, Mode::kIdle, Action::kEnterIdle},
      {Signal::kIdleTimeout, Mode::kEngineOff, Action::kShutdownEngine},
  };
  fsvf::TimeNs t = 10;
  for (const auto& st : steps) {
    const Mode before = sel.Current();
    const auto ev = sel.Apply(st.s, t);
    REQUIRE(ev.has_value());
    CHECK(ev->from == before);
    CHECK(ev->to == st.expect);
    CHECK(ev->action == st.action);
    CHECK(ev->t_ns == t);
    CHECK(sel.Current() == st.expect);
    CHECK(sel.ModeEntryTime() == t);
    // Every signal the table ignores in the new mode leaves the mode alone.
    for (int i = 0; i < kSignalCount; ++i) {
      const auto s = static_cast<Signal>(i);
      if (Lookup(sel.Current(), s).disposition != Disposition::kIgnored) continue;
      CHECK_FALSE(sel.Apply(s, t + 1).has_value());
      CHECK(sel.Current() == st.expect);
      CHECK(sel.ModeEntryTime() == t);
    }
    t += 100;
  }
}

TEST_CASE("Mode codes are the reference's -1..4", "[mvm][mode_selector]") {
  CHECK(ModeCode(Mode::kEngineOff) == -1);
  CHECK(ModeCode(Mode::kEngineStartup) == 0);
  CHECK(ModeCode(Mode::kTakeoff) == 1);
  CHECK(ModeCode(Mode::kOptimal) == 2);
  CHECK(ModeCode(Mode::kLanding) == 3);
  CHECK(ModeCode(Mode::kIdle) == 4);
}
