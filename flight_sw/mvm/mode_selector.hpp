#pragma once
// Flight mode selector: the reference's modes as a declarative state machine.
//
// The whole behaviour is the table kModeTable: for every (mode, signal) pair it says either
// "transition to `next` and perform `action`" or "ignored" (explicitly, with the reason in the table).
// There is no undefined pair; mode_selector_test walks the table. The selector is a pure core: the
// flight software evaluates the signals each G&C period and feeds them in; time is an input.
#include <array>
#include <cstdint>
#include <optional>

#include "common/time/time.hpp"

namespace fsvf::mvm {

/// The reference's flight modes, with their numeric codes (logged, sent in ActuatorCommand::mode).
enum class Mode : std::int8_t {
  kEngineOff = -1,
  kEngineStartup = 0,
  kTakeoff = 1,
  kOptimal = 2,
  kLanding = 3,
  kIdle = 4,
};
inline constexpr int kModeCount = 6;

/// Conditions the flight software detects; each is fed to the selector when it holds.
enum class Signal : std::uint8_t {
  kStartCommand,             ///< mission time reached engine_start_time_s
  kFirstTrajectoryReady,     ///< first plan applied and the engine running at idle
  kStartupTimeout,           ///< no flyable first plan within startup_timeout_s of the engine start
  kTakeoffAltitudeReached,   ///< takeoff guidance reached its end altitude
  kLandingAltitudeReached,   ///< descent plan below the landing start altitude (or plan exhausted)
  kTouchdown,                ///< weight on legs / touchdown event
  kIdleTimeout,              ///< idle_time_s spent in idle
  kShutdownCommand,          ///< operator / mission shutdown command
  kSolverFailure,            ///< solver failed or threw (or forced by the mission)
  kEngineFailure,            ///< engine reports kFailed
  kInfeasibleLand,           ///< declared: thrust below weight / fuel short -> land where it is
  kInfeasibleTerminate,      ///< declared: minimum thrust above weight -> the engine must be cut
};
inline constexpr int kSignalCount = 12;

/// What the flight software does on a transition.
enum class Action : std::uint8_t {
  kNone,
  kStartEngine,        ///< request engine start, request the first plan
  kBeginTakeoff,       ///< vertical takeoff guidance over the pad
  kBeginOptimal,       ///< anchor the first plan at the current time, fly plans
  kBeginLanding,       ///< landing guidance over the current landing pad
  kEmergencyLanding,   ///< landing guidance over the closest abort pad, no more plans
  kEnterIdle,          ///< engine at minimum, start the idle timer
  kShutdownEngine,     ///< cut fuel
  kSafeLanding,        ///< declared infeasible: vertical landing where the vehicle is, no more plans
};

enum class Disposition : std::uint8_t {
  kUndefined = 0,   ///< never valid in the table (a missing entry); the test rejects it
  kTransition,
  kIgnored,
};

struct TableEntry {
  Disposition disposition = Disposition::kUndefined;
  Mode next = Mode::kEngineOff;
  Action action = Action::kNone;
  const char* why = "";   ///< short rationale (ignored pairs) or name of the transition
};

using ModeTable = std::array<std::array<TableEntry, kSignalCount>, kModeCount>;

/// One row of the declarative table: (mode, signal) -> entry.
struct ModeRow {
  Mode mode = Mode::kEngineOff;
  Signal signal = Signal::kStartCommand;
  TableEntry entry;
};
inline constexpr int kModeRowCount = kModeCount * kSignalCount;
/// The rows as written (the test checks each pair appears exactly once).
[[nodiscard]] const std::array<ModeRow, kModeRowCount>& GetModeRows();

/// The table (mode index = code + 1, signal index = enum value).
[[nodiscard]] const ModeTable& GetModeTable();
[[nodiscard]] const TableEntry& Lookup(Mode mode, Signal signal);

[[nodiscard]] constexpr int ModeIndex(Mode m) { return static_cast<int>(m) + 1; }
[[nodiscard]] constexpr Mode ModeFromIndex(int i) { return static_cast<Mode>(i - 1); }
[[nodiscard]] constexpr int ModeCode(Mode m) { return static_cast<int>(m); }
[[nodiscard]] const char* ModeName(Mode m);
[[nodiscard]] const char* SignalName(Signal s);
[[nodiscard]] const char* ActionName(Action a);

/// A mode transition (every one is logged by the flight software as an MvmEvent).
struct TransitionEvent {
  TimeNs t_ns = 0;
  Mode from = Mode::kEngineOff;
  Mode to = Mode::kEngineOff;
  Signal signal = Signal::kStartCommand;
  Action action = Action::kNone;
};

/// Holds the current mode; Apply() looks the pair up in the table. No allocation, no exceptions.
class ModeSelector {
 public:
  explicit ModeSelector(Mode initial = Mode::kEngineOff) : mode_(initial) {}
  /// Feeds one signal at time t; returns the transition if the table says so.
  std::optional<TransitionEvent> Apply(Signal signal, TimeNs t_ns);
  [[nodiscard]] Mode Current() const { return mode_; }
  [[nodiscard]] TimeNs ModeEntryTime() const { return entry_t_ns_; }

 private:
  Mode mode_;
  TimeNs entry_t_ns_ = 0;
};

}  // namespace fsvf::mvm
