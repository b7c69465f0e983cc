#pragma once
// The run record: one struct for every run of the facility (FES, each SVF process, the SVF verdict,
// later a campaign row), one writer and one reader of its `summary.json`.
//
// Both processes fill their half (the simulator's truth facts, the flight software's plan and mode
// facts) without knowing each other; the facility joins the halves and adds the verdict. A fact
// that does not exist (no touchdown, no verdict yet) is std::nullopt here and `null` in the file.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"
#include "common/math/types.hpp"
#include "common/run/invalid_kind.hpp"

namespace fsvf::run {

enum class RunKind : std::uint8_t { kFes, kSvfLockstep, kSvfRealtime, kOpenLoop };
/// "FES", "SVF lockstep", "SVF real time", "open loop" (plot titles, reports, summary.json).
[[nodiscard]] const char* RunKindLabel(RunKind k);

/// Where the numbers came from: enough to rerun the run.
struct Provenance {
  std::string git_revision;
  std::string version;
  std::string mission_file;
  std::string vehicle_file;
  std::uint64_t seed = 0;               ///< the mission's seed (sensors and turbulence derive from it)
  std::vector<std::string> overrides;   ///< command-line --set/--seed, in order
  std::string config_digest;            ///< FNV-1a of the resolved mission + vehicle text
};

/// Provenance of a run from its inputs: git revision and version of this build, the files, the seed,
/// the overrides and a digest of the mission file, the vehicle file and the overrides as given.
/// Throws std::runtime_error naming a file it cannot read.
[[nodiscard]] Provenance MakeProvenance(const std::string& mission_file, const std::string& vehicle_file,
                                        std::uint64_t seed, std::vector<std::string> overrides = {});

/// The overrides as the user wrote them ("--set a.b=1", "--seed 7"), for Provenance::overrides.
[[nodiscard]] std::vector<std::string> OverrideOrigins(const std::vector<ConfigOverride>& overrides);

/// The simulator's truth at touchdown.
struct TouchdownFacts {
  double t_s = 0.0;
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  double vertical_speed_mps = 0.0;  ///< Up component, negative when descending
  double tilt_deg = 0.0;
  double rate_norm_dps = 0.0;
  double mass_kg = 0.0;
};

/// The truth's braking certificate at the first propulsion fault in flight (vehicle_sim/braking_bound.hpp):
/// the fault state and the touchdown speed of the ideal braking response (full thrust at once, upright,
/// no vane loss), a lower bound on what any flight software could get.
struct BrakingBoundFacts {
  double t_fault_s = 0.0;
  std::string fault_kind;            ///< thrust_range, thrust_efficiency, engine_out
  double height_m = 0.0;             ///< CoM height at the fault
  double v_up_mps = 0.0;             ///< vertical speed at the fault (negative descending)
  double mass_kg = 0.0;
  double thrust_N = 0.0;             ///< produced at the fault
  double thrust_max_N = 0.0;         ///< produced thrust available at the fault height
  double weight_N = 0.0;
  double soft_speed_mps = 0.0;       ///< the "braked" speed the bound used
  std::optional<double> min_touchdown_speed_mps;  ///< nullopt: it can still brake to soft_speed
  std::optional<double> soft_at_height_m;         ///< where it reaches soft_speed (nullopt: it hits first)
  bool capped = false;               ///< neither within the time cap: no certificate
};

/// What the simulator knows of the flight (truth).
struct SimFacts {
  std::optional<TouchdownFacts> touchdown;  ///< nullopt: never touched down after lift-off
  std::optional<BrakingBoundFacts> braking_bound;  ///< nullopt: no propulsion fault in flight
  bool ever_airborne = false;
  double max_altitude_m = 0.0;              ///< CoM height above the ground, maximum over the run
  double initial_mass_kg = 0.0;
  double final_mass_kg = 0.0;               ///< at touchdown if there was one, else at the end
  [[nodiscard]] double FuelUsedKg() const { return initial_mass_kg - final_mass_kg; }
};

/// One plan result as the flight software saw it (applied or failed).
struct PlanOutcome {
  std::uint32_t id = 0;
  double t_s = 0.0;
  bool applied = false;     ///< false: failed
  std::string what;         ///< applied: the problem kind (min_fuel, min_landing_error); failed: status
  std::string reason;       ///< why it was requested (first_plan, retarget, propulsion_fault, ...)
  double solve_ms = 0.0;
  int iterations = 0;
};

/// What the flight software knows of the flight.
struct FswFacts {
  std::vector<int> mode_sequence;   ///< every mode entered, from -1 (engine off)
  int final_mode = -1;
  bool emergency = false;
  std::vector<PlanOutcome> plans;   ///< in the order the results were handled
  /// Declared infeasibility (thrust_below_weight, min_thrust_above_weight, fuel_short, unreachable),
  /// when, and the safe action taken; nullopt: none declared.
  std::optional<std::string> declared_infeasibility;
  std::optional<double> declared_at_s;
  std::optional<std::string> safe_action;
  int retargets_accepted = 0;       ///< in landing guidance (divert)
  int retargets_rejected = 0;
  [[nodiscard]] int PlansApplied() const;
  [[nodiscard]] std::vector<std::string> AppliedReasons() const;
  [[nodiscard]] bool MinErrorUsed() const;
};

/// The facts the pass criteria judge, joined from both halves (facility). Absent = nullopt.
struct FlightFacts {
  bool touched_down = false;
  bool ever_airborne = false;
  double max_altitude_m = 0.0;
  std::optional<std::string> touchdown_pad;     ///< pad closest to the touchdown point
  std::optional<double> landing_error_m;        ///< horizontal distance to the criteria's pad
  std::optional<double> touchdown_vz_mps;       ///< descent speed, positive down
  std::optional<double> tilt_deg;
  std::optional<double> rate_norm_dps;
  std::optional<double> fuel_used_kg;
  int plans_applied = 0;
  std::vector<std::string> plan_reasons;        ///< reasons of applied plans
  bool min_error_used = false;
  bool emergency = false;
  int final_mode = -1;
  std::optional<double> touchdown_t_s;           ///< mission time of the touchdown
  std::optional<std::string> declared_infeasibility;  ///< as the flight software declared it
  std::optional<double> declared_at_s;
  std::optional<std::string> safe_action;
  std::optional<BrakingBoundFacts> braking_bound;  ///< the simulator's certificate (nullopt: no propulsion fault)
};

struct Verdict {
  bool pass = false;
  std::vector<std::string> failures;  ///< one sentence per unmet criterion
  /// Set when the mission expects a declared infeasibility and the flight declared and handled it.
  std::optional<std::string> declared_infeasibility;
};

/// How the real-time link served one SVF process (SVF real time only; nullopt elsewhere, `null` in
/// the file). Command ages are in G&C periods (k - the step of the SensorFrame the command answers)
/// and exist only where commands are applied (the simulator); elsewhere they are null.
struct LinkHealth {
  std::optional<std::uint64_t> commands_applied;      ///< fresh commands applied (late ones included)
  std::optional<std::uint64_t> commands_late;         ///< applied with age >= 2
  std::optional<std::uint64_t> commands_stale;        ///< received too old: never applied
  std::optional<std::uint64_t> periods_held;          ///< periods flown on the held last command
  std::optional<double> command_age_p50_periods;      ///< of the applied commands
  std::optional<double> command_age_p99_periods;
  std::optional<double> command_age_max_periods;
  std::optional<double> command_in_effect_max_age_periods;  ///< held ones included: the validity figure
  std::optional<double> max_wakeup_lateness_ms;       ///< this process's own loop
  std::optional<double> frame_loss_fraction;          ///< inbound, from sequence numbers; null below 100 frames
  std::uint64_t frames_superseded = 0;                ///< skipped by latest-wins (a newer one won)
  std::optional<std::uint64_t> commands_old;          ///< not newer than the command in effect: never applied
  std::optional<std::uint64_t> periods_held_old;      ///< flown on a command older than 2 periods
  std::optional<double> periods_held_old_fraction;    ///< of the periods since the first command
  std::optional<std::uint64_t> periods_held_old_max_window;  ///< most within any 100 periods
  std::optional<std::uint64_t> frames_late;           ///< inbound, arrived behind a newer one (reordered)
  std::optional<std::uint64_t> frames_duplicate;      ///< inbound, a sequence number again: dropped
  std::optional<std::uint64_t> frames_implausible;    ///< inbound, a sequence jump beyond the window: dropped
};

struct RunRecord {
  RunKind kind = RunKind::kFes;
  std::string producer;              ///< fes, vehicle_sim, flight_sw, svf_verdict
  /// SVF: the two processes' session ids agreed in the handshake ("vehicle_sim's-flight_sw's", 8 hex
  /// digits each), the same in both halves of one run; null in the FES and before the handshake.
  std::optional<std::string> run_id;
  std::string mission;
  std::string expected_outcome;
  Provenance provenance;

  bool valid = true;                 ///< false: the facility failed (link, peer), the flight says nothing
  /// Why (invalid only). A process's own record says what it saw ("stalled: ..." when its own loop
  /// woke too late, "command age ..." when the commands it applies were too old); svf_verdict prefixes
  /// the process name ("vehicle_sim: stalled: ...").
  std::string invalid_reason;
  /// The kind of the reason (invalid only; summary.json `invalid_kind`, null when valid). Readers
  /// decide on it, never on the sentence.
  std::optional<InvalidKind> invalid_kind;

  std::optional<SimFacts> sim;       ///< filled by whoever ran the simulator
  std::optional<FswFacts> fsw;       ///< filled by whoever ran the flight software
  std::optional<FlightFacts> facts;  ///< joined and judged by the facility
  std::optional<Verdict> verdict;
  nlohmann::json criteria;           ///< the pass criteria judged against (null if none)

  std::optional<std::string> command_digest;  ///< FNV-1a of every ActuatorCommand's bytes
  std::optional<std::uint64_t> commands;
  std::optional<double> sim_time_s;
  std::optional<double> wall_time_s;
  std::optional<double> realtime_factor;
  std::optional<LinkHealth> link_health;      ///< SVF real time: set by each process for its side

  /// Producer-specific sections, each written by one ToJson of its own type: counters (simulator,
  /// flight_software, link), solves, executive timing, time split...
  nlohmann::json details = nlohmann::json::object();
};

/// "PASS", "FAIL", "INVALID: reason" or "no verdict" (summary.json `verdict`, stable).
[[nodiscard]] std::string VerdictText(const RunRecord& r);
/// In words (summary.json `outcome`, the one-line summary): "pass", "infeasible, declared and handled:
/// REASON", "fail: FAILURES" (joined with "; "), "invalid: reason" or "no verdict".
[[nodiscard]] std::string OutcomeText(const RunRecord& r);
/// Exit code of a judged run: 0 pass, 1 verdict fail, 3 invalid run (2 is bad input, earlier).
[[nodiscard]] int ExitCode(const RunRecord& r);

[[nodiscard]] nlohmann::json ToJson(const RunRecord& r);
/// Reads a record written by ToJson. Throws std::runtime_error "`what`: key: reason".
[[nodiscard]] RunRecord RunRecordFromJson(const nlohmann::json& j, const std::string& what);

/// Writes DIR/summary.json (throws std::runtime_error naming the file).
void WriteSummary(const std::filesystem::path& dir, const RunRecord& r);
/// Reads FILE (a summary.json). Throws std::runtime_error naming the file and the key.
[[nodiscard]] RunRecord ReadSummary(const std::filesystem::path& file);

/// Writes `text` to `path`; throws std::runtime_error naming the file on any failure.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace fsvf::run
