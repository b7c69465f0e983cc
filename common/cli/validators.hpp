#pragma once
// Validators for numeric and output options (CLI11, header only). CLI11's own Range/PositiveNumber
// let NaN through (every comparison with NaN is false) and accept inf; these read the text with
// strtod and require a finite number, so `--peer-timeout-s nan` or `-1` is a usage error (exit 2
// through ParseCommandLine) whose message names the option:
//   "--peer-timeout-s: 'nan' is not a finite number".
//
//   app.add_option("--peer-timeout-s", s, "...")->check(fsvf::cli::Positive());
//   app.add_option("--out", json, "...")->check(fsvf::cli::WritableFile());
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

namespace fsvf::cli {

namespace detail {
// "" if `text` is a finite number in [lo, hi] (open at lo if lo_open), else the reason.
inline std::string CheckFinite(const std::string& text, double lo, double hi, bool lo_open) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return "'" + text + "' is not a number";
  if (!std::isfinite(x) || errno == ERANGE) return "'" + text + "' is not a finite number";
  std::ostringstream s;
  s.precision(17);
  if (lo_open ? !(x > lo) : !(x >= lo)) {
    s << "'" << text << "' must be " << (lo_open ? "> " : ">= ") << lo;
    return s.str();
  }
  if (!(x <= hi)) {
    s << "'" << text << "' must be <= " << hi;
    return s.str();
  }
  return "";
}
}  // namespace detail

/// A finite number in [lo, hi].
[[nodiscard]] inline CLI::Validator FiniteRange(double lo, double hi) {
  return CLI::Validator([lo, hi](std::string& t) { return detail::CheckFinite(t, lo, hi, false); }, "");
}
/// Any finite number.
[[nodiscard]] inline CLI::Validator Finite() {
  return FiniteRange(std::numeric_limits<double>::lowest(), std::numeric_limits<double>::max());
}
/// A finite number > 0 (durations, timeouts, tolerances).
[[nodiscard]] inline CLI::Validator Positive() {
  return CLI::Validator(
      [](std::string& t) { return detail::CheckFinite(t, 0.0, std::numeric_limits<double>::max(), true); }, "");
}
/// A finite number >= 0.
[[nodiscard]] inline CLI::Validator NonNegative() {
  return CLI::Validator(
      [](std::string& t) { return detail::CheckFinite(t, 0.0, std::numeric_limits<double>::max(), false); }, "");
}
/// An integer in [lo, hi] (CLI11 checks the type; this names the bounds).
[[nodiscard]] inline CLI::Validator IntRange(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& t) -> std::string {
        errno = 0;
        char* end = nullptr;
        const long long x = std::strtoll(t.c_str(), &end, 10);
        if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE) return "'" + t + "' is not an integer";
        if (x < lo || x > hi) return "'" + t + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        return "";
      },
      "");
}

/// An output file that can be written: checked at parse time, so a long run never ends on an
/// unwritable path (exit 2, errno's reason). Parent folders are created as the writers would; a
/// file created by the check is removed again.
[[nodiscard]] inline CLI::Validator WritableFile() {
  return CLI::Validator(
      [](std::string& t) -> std::string {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (t.empty()) return "empty path";
        if (fs::is_directory(t, ec)) return "'" + t + "' is a directory";
        const fs::path p(t);
        if (p.has_parent_path() && !fs::exists(p.parent_path(), ec)) {
          fs::create_directories(p.parent_path(), ec);
          if (ec) return "cannot create folder '" + p.parent_path().string() + "': " + ec.message();
        }
        const bool existed = fs::exists(p, ec);
        const int fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
        if (fd < 0) return "cannot write '" + t + "': " + std::strerror(errno);
        ::close(fd);
        if (!existed) ::unlink(t.c_str());
        return "";
      },
      "");
}

/// An output folder files can be written in (created if absent, as the writers would): checked at
/// parse time with a probe file that is removed again.
[[nodiscard]] inline CLI::Validator WritableFolder() {
  return CLI::Validator(
      [](std::string& t) -> std::string {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (t.empty()) return "empty path";
        if (fs::exists(t, ec) && !fs::is_directory(t, ec)) return "'" + t + "' exists and is not a folder";
        fs::create_directories(t, ec);
        if (ec) return "cannot create folder '" + t + "': " + ec.message();
        std::string probe = (fs::path(t) / ".fsvf_probe_XXXXXX").string();
        const int fd = ::mkstemp(probe.data());
        if (fd < 0) return "cannot write in '" + t + "': " + std::strerror(errno);
        ::close(fd);
        ::unlink(probe.c_str());
        return "";
      },
      "");
}

}  // namespace fsvf::cli
