#pragma once
// `--set key.path=value` (repeatable) and `--seed N` for every executable that reads a mission
// (CLI11, header only). The syntax is checked while parsing, so a malformed value is a usage error
// (exit 2 through ParseCommandLine, CLI11 names the option); whether the path exists and the value
// is valid is decided by the mission loader (ConfigError naming the override, exit 2).
//
//   CLI::App app{"..."};
//   fsvf::OverrideOptions overrides(app);
//   if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
//   ConfigNode root = ConfigNode::LoadFile(mission, overrides.Overrides());
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/config/config_node.hpp"

namespace fsvf {

class OverrideOptions {
 public:
  /// Registers both options on `app`; this object must outlive app.parse().
  explicit OverrideOptions(CLI::App& app) {
    app.add_option("--set", sets_,
                   "override a mission value before it is validated: key.path=value, value in YAML "
                   "(list elements by index: faults.0.t_s=34; environment.wind.steady_I_mps=[0,3,0]); "
                   "repeatable, applied in order")
        ->type_name("KEY=VALUE")
        ->default_str("")  // none (an empty list is not a default worth showing)
        ->allow_extra_args(false)
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
              try {
                (void)ParseOverride(text, "'" + text + "'");
              } catch (const ConfigError& e) {
                return e.what();
              }
              return "";
            },
            ""));  // no description: the help shows the type name only
    app.add_option("--seed", seed_, "mission seed, a non-negative integer (same as --set seed=N, applied last)")
        ->type_name("N")
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
              const bool digits = !text.empty() && text.size() <= 19 &&
                                  text.find_first_not_of("0123456789") == std::string::npos;
              return digits ? "" : "'" + text + "' is not a non-negative integer";
            },
            ""));
  }
  OverrideOptions(const OverrideOptions&) = delete;
  OverrideOptions& operator=(const OverrideOptions&) = delete;
  ~OverrideOptions() = default;

  /// The overrides for the mission loader: every --set in command-line order, then --seed.
  [[nodiscard]] std::vector<ConfigOverride> Overrides() const {
    std::vector<ConfigOverride> out;
    out.reserve(sets_.size() + 1);
    for (const std::string& s : sets_) out.push_back(ParseOverride(s));
    if (!seed_.empty()) out.push_back(SeedOverride(seed_));
    return out;
  }

 private:
  std::vector<std::string> sets_;
  std::string seed_;
};

}  // namespace fsvf
