#pragma once
// What a mission requires of a flight (`pass_criteria:` of a mission file), and the verdict.
// Every mission states its expected outcome, so `pass` means the flight did what the mission requires.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"
#include "common/params/mission_header.hpp"
#include "common/run/run_record.hpp"

namespace fsvf::facility {

enum class ExpectedOutcome {
  kLanding,           ///< touchdown on `landing_pad` within the touchdown limits
  kEmergencyLanding,  ///< solver failure in mode 2, touchdown on the closest abort pad
  kMinErrorLanding,   ///< fuel-short: min-landing-error guidance used, touchdown within the stated error
  kNoTakeoff,         ///< no trajectory during warm-up: never leaves the ground, ends idle / engine off
  kDeclaredInfeasible,  ///< the mission cannot be flown: the flight software declares `infeasibility`
                        ///< before any touchdown and takes its safe action
};

struct PassCriteria {
  ExpectedOutcome expect = ExpectedOutcome::kLanding;
  std::string landing_pad = "landing";  ///< pad the landing error is measured to
  double landing_error_max_m = 1.0;     ///< horizontal distance touchdown - pad
  double touchdown_vz_mps = 0.5;        ///< expected descent speed at touchdown (positive down)
  double touchdown_vz_tol_mps = 0.1;
  double tilt_max_deg = 5.0;
  double rate_norm_max_dps = 10.0;
  int min_plans_applied = 1;
  std::vector<std::string> required_plan_reasons;  ///< e.g. retarget, propulsion_fault, tracking_error
  double ground_altitude_max_m = 0.05;  ///< kNoTakeoff: the CoM never rises above this
  /// kDeclaredInfeasible: thrust_below_weight, min_thrust_above_weight, fuel_short or unreachable.
  std::string infeasibility;
  /// kDeclaredInfeasible: optional latest mission time of the declaration (absent: before touchdown).
  std::optional<double> declare_by_s;
  /// kDeclaredInfeasible: the safe action is a landing that must succeed (fuel_short: declared while
  /// the fuel covers a vertical landing): a touchdown within touchdown_vz +/- tol, tilt and rate.
  bool safe_touchdown = false;
  /// kLanding: "a landing on the pad, or, when the truth certifies that no soft landing existed after
  /// the propulsion fault (the simulator's braking bound), the flight software's `cannot_brake`
  /// declaration and its safe action" (docs/missions.md, "Pass criteria").
  bool allow_cannot_brake = false;
  double cannot_brake_declare_within_s = 1.0;   ///< declared at most this long after the fault
  double cannot_brake_speed_margin_mps = 1.0;   ///< touchdown speed <= the bound + this (detection, control)
};

[[nodiscard]] PassCriteria ParsePassCriteria(ConfigNode& criteria);
[[nodiscard]] const char* ToString(ExpectedOutcome e);

/// What the flight did, in the terms the criteria use (joined from both halves of a run record).
using run::FlightFacts;
using run::Verdict;

/// Joins the simulator's and the flight software's facts; the landing error is measured to the
/// criteria's pad, the touchdown pad is the pad closest to the touchdown point.
[[nodiscard]] FlightFacts JoinFacts(const PassCriteria& c, const std::vector<PadParams>& pads,
                                    const run::SimFacts& sim, const run::FswFacts& fsw);

[[nodiscard]] Verdict Evaluate(const PassCriteria& c, const FlightFacts& f);
[[nodiscard]] nlohmann::json ToJson(const PassCriteria& c);

/// Joins record.sim and record.fsw (both must be there), judges them and fills record.facts,
/// record.verdict and record.criteria. The one verdict path of the FES and the SVF.
void Judge(const PassCriteria& c, const std::vector<PadParams>& pads, run::RunRecord& record);

/// One line for a terminal (fes, svf_verdict): mission, run kind, verdict, landing error (or
/// "no touchdown"), touchdown speed, tilt, fuel, plans applied, command digest.
[[nodiscard]] std::string OneLineSummary(const run::RunRecord& r);

}  // namespace fsvf::facility
