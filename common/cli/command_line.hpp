#pragma once
// Command-line conventions shared by every executable (CLI11, header only): `--version` prints
// "<name> <version> (<git revision>)"; --help and --version exit 0, a usage error exits 2 (the
// project's bad-input code, docs/exit_codes.md; never CLI11's 106-114) after CLI11 has printed it.
// Numeric and output options take the validators of common/cli/validators.hpp (CLI11's own let
// nan through); ctest cli:exit_codes holds every executable to this.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace fsvf {

/// Options added after this show their default in --help (call it first, right after the App).
inline void ShowDefaults(CLI::App& app) { app.option_defaults()->always_capture_default(); }

inline void AddVersionFlag(CLI::App& app, const std::string& name) {
  app.set_version_flag("--version", name + " " + FSVF_VERSION + " (" + FSVF_GIT_REVISION + ")",
                       "print the version and git revision and exit");
}

/// std::nullopt: run; otherwise the exit code to return from main.
[[nodiscard]] inline std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace fsvf
