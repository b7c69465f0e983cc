#pragma once
// What a mission requires of a flight (`pass_criteria:` of a mission file), and the verdict.
// Every mission states its expected outcome, so `pass` means the flight did what the mission requires.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/config_node.hpp"

namespace fsvf::fes {

enum class ExpectedOutcome {
  kLanding,           ///< touchdown on `landing_pad` within the touchdown limits
  kEmergencyLanding,  ///< solver failure in mode 2, touchdown on the closest abort pad
  kMinErrorLanding,   ///< fuel-short: min-landing-error guidance used, touchdown within the stated error
  kNoTakeoff,         ///< no trajectory during warm-up: never leaves the ground, ends idle / engine off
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
};

[[nodiscard]] PassCriteria ParsePassCriteria(ConfigNode& criteria);
[[nodiscard]] const char* ToString(ExpectedOutcome e);

/// What the flight did, in the terms the criteria use.
struct FlightFacts {
  bool touched_down = false;
  bool ever_airborne = false;
  double max_altitude_m = 0.0;
  std::string touchdown_pad;         ///< pad closest to the touchdown point
  double landing_error_m = 0.0;      ///< to the criteria's pad
  double touchdown_vz_mps = 0.0;     ///< descent speed, positive down
  double tilt_deg = 0.0;
  double rate_norm_dps = 0.0;
  int plans_applied = 0;
  std::vector<std::string> plan_reasons;  ///< reasons of applied plans
  bool min_error_used = false;
  bool emergency = false;
  int final_mode = -1;
};

struct Verdict {
  bool pass = false;
  std::vector<std::string> failures;  ///< one sentence per unmet criterion
};

[[nodiscard]] Verdict Evaluate(const PassCriteria& c, const FlightFacts& f);
[[nodiscard]] nlohmann::json ToJson(const PassCriteria& c);

}  // namespace fsvf::fes
