#pragma once
// The one JSON form of the link statistics (summary.json of both SVF processes, soak, reports).
#include <string>

#include <nlohmann/json.hpp>

#include "link/link_endpoint.hpp"

namespace fsvf::link {

[[nodiscard]] nlohmann::json ToJson(const LinkStats& s);
/// One line for the end-of-run message: what came in and what was rejected, by reason.
[[nodiscard]] std::string SummaryLine(const LinkStats& s);
/// Closes a run's --record-link FILE and describes it for the record (`details.link_recording`);
/// a failed write is said on stderr, naming the process.
[[nodiscard]] nlohmann::json CloseRecording(LinkRecordWriter& w, const std::string& file, const char* process);

}  // namespace fsvf::link
