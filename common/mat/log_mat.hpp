#pragma once
// A run's CSV logs (header `name {unit}`, numbers) as one MAT v5 file for MATLAB:
//   s = load('logs.mat'); plot(s.sim.t, s.sim.r_up); s.sim.units.r_up   % 'm'
// One struct per log (`sim` <- log.csv, `flight` <- flight_log.csv), a double column vector per CSV
// column (names made valid MATLAB identifiers), and a `units` sub-struct with the unit strings.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fsvf::mat {

/// One CSV log read into columns. names/units come from the `name {unit}` header, unmodified.
struct CsvLog {
  std::vector<std::string> names;
  std::vector<std::string> units;                 ///< "" when a header cell has no `{unit}`
  std::vector<std::vector<double>> columns;       ///< columns[i][row]
};

/// Reads a CSV log. Throws std::runtime_error "FILE:LINE: reason" on a malformed file (missing or
/// duplicate header names, wrong field count, a field that is not a number).
[[nodiscard]] CsvLog ReadCsvLog(const std::filesystem::path& csv);

/// A valid, unique MATLAB identifier for each name (at most 63 characters; invalid characters become
/// '_', a leading non-letter or a keyword gets an 'x' prefix; clashes, also with `reserved`, get _2, _3...).
[[nodiscard]] std::vector<std::string> MatlabNames(const std::vector<std::string>& names,
                                                   const std::vector<std::string>& reserved = {});

/// One struct variable of a MAT file: `name` = the MATLAB variable name, `log` its columns.
struct MatStruct {
  std::string name;
  CsvLog log;
};

/// Writes the structs to a MAT v5 file (zlib-compressed; values bit-exact). Written to FILE.tmp and
/// renamed, so a reader never sees half a file. Throws std::runtime_error naming the file.
void WriteLogsMat(const std::filesystem::path& mat_file, const std::vector<MatStruct>& structs);

/// Converts the CSV logs of a run folder to run_dir/logs.mat and returns that path:
/// `sim` <- log.csv, `flight` <- flight_log.csv, each looked for in run_dir, else in the SVF
/// subfolder (run_dir/vehicle_sim/log.csv, run_dir/flight_sw/flight_log.csv). Throws
/// std::runtime_error if neither log exists or one is malformed (FILE:LINE: reason).
std::filesystem::path WriteRunLogsMat(const std::filesystem::path& run_dir);

}  // namespace fsvf::mat
