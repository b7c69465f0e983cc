#pragma once
// The flight software's half of a run record and its run-folder files, written the same way by the
// FES and by the flight_sw process: flight_log.csv (one row per period), events.csv, plans.json, and
// the facts and counters that go into summary.json.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/run/run_record.hpp"
#include "flight_sw/core/flight_log.hpp"
#include "flight_sw/core/flight_software.hpp"
#include "flight_sw/core/plan_record.hpp"

namespace fsvf::fsw {

/// flight_log.csv through CsvLogWriter (header `name {unit}`, time first). Throws std::runtime_error
/// naming the file if it cannot be opened.
class FlightLogFile {
 public:
  explicit FlightLogFile(const std::filesystem::path& path);
  void Write(const FlightLogRow& row) { writer_.Write(row); }
  /// Flushes; throws std::runtime_error naming the file on a write error.
  void Close();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  CsvLogWriter writer_;
};

/// Modes entered, emergency and every plan result (applied or failed), from the MVM events.
[[nodiscard]] run::FswFacts FswFactsOf(const std::vector<MvmEvent>& events, mvm::Mode final_mode);
[[nodiscard]] nlohmann::json ToJson(const FlightSwCounters& c);

/// events.csv, plans.json; and summary.json's flight-software sections ("flight_software" counters
/// and "solves") added to record.details, the facts to record.fsw.
void WriteFlightSwOutputs(const std::filesystem::path& dir, const std::string& mission_name,
                          const FlightSoftware& core, std::vector<PlanRecord>& plans,
                          run::RunRecord& record);

}  // namespace fsvf::fsw
