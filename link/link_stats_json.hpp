#pragma once
// The one JSON form of the link statistics (summary.json of both SVF processes, soak, reports).
#include <nlohmann/json.hpp>

#include "link/link_endpoint.hpp"

namespace fsvf::link {

[[nodiscard]] nlohmann::json ToJson(const LinkStats& s);

}  // namespace fsvf::link
