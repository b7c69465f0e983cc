#pragma once
// Live progress of an SVF run, one line a second of wall time, from the flight log rows (so the same
// in real time, on the logger thread, and in lockstep, inline): sim time, mode, altitude above the
// landing pad, horizontal distance to it, speed, the plan flown. A thin adapter: it only formats and
// writes to the stream it is given (flight_sw --progress FILE; scripts/svf gives its terminal).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/params/mission_header.hpp"
#include "flight_sw/core/flight_log.hpp"

namespace fsvf::app {

class ProgressLine {
 public:
  ProgressLine(std::FILE* out, std::vector<Pad> pads) : out_(out), pads_(std::move(pads)) {}
  /// Prints `row` if a second of wall time has passed since the last line (the first row at once).
  void OnRow(const fsw::FlightLogRow& row);
  /// The line of `row` (for tests and the last line of the run).
  [[nodiscard]] std::string Format(const fsw::FlightLogRow& row) const;

 private:
  std::FILE* out_;
  std::vector<Pad> pads_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace fsvf::app
