#pragma once
// RFC 4180 CSV: a field is quoted when it holds a comma, a quote or a line break; quotes doubled.
#include <string>
#include <vector>

namespace fsvf::campaign {

[[nodiscard]] std::string CsvField(const std::string& s);
[[nodiscard]] std::string CsvLine(const std::vector<std::string>& fields);  ///< with "\n"
/// Parses a whole file's text into rows (quoted fields may hold commas and line breaks).
/// Throws std::runtime_error naming `what` and the line on an unterminated quote.
[[nodiscard]] std::vector<std::vector<std::string>> ParseCsv(const std::string& text, const std::string& what);

}  // namespace fsvf::campaign
