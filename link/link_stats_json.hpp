#pragma once
// The one JSON form of the link statistics (summary.json of both SVF processes, soak, reports).
#include <string>

#include <nlohmann/json.hpp>

#include "link/link_endpoint.hpp"

namespace fsvf::link {

[[nodiscard]] nlohmann::json ToJson(const LinkStats& s);
/// One line for the end-of-run message: what came in and what was rejected, by reason.
[[nodiscard]] std::string SummaryLine(const LinkStats& s);

}  // namespace fsvf::link
