#pragma once
// YAML problem files for the guidance tools and tests (config/guidance/*.yaml). Strict: unknown and
// duplicate keys are rejected with "file:line:col: key: reason" (fsvf::ConfigError).
#include <string>

#include "common/config/config_node.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace fsvf::guidance {

struct GuidanceCase {
  std::string name;
  OptimalProblem problem;
  SolverOptions solver;
};

/// Reads one problem from an open config tree (calls Finish()).
[[nodiscard]] GuidanceCase ReadGuidanceCase(ConfigNode& root);
/// Loads and reads a file; throws ConfigError.
[[nodiscard]] GuidanceCase LoadGuidanceCase(const std::string& path);

}  // namespace fsvf::guidance
