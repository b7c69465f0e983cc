#pragma once
// CSV log of a run: header "name {unit}", time first ("t {s}"), one row per G&C step.
// Opens in PlotJuggler, MATLAB readtable and pandas. Doubles in shortest round-trip form.
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/msg/messages.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::vsim {

class SimLog {
 public:
  /// Opens (truncates) `path` and writes the header; throws std::runtime_error if it cannot.
  explicit SimLog(const std::string& path);
  ~SimLog();
  SimLog(const SimLog&) = delete;
  SimLog& operator=(const SimLog&) = delete;

  /// One row: the truth at truth.t_ns (period `step`, the SensorFrame's step: the key that joins this
  /// log with flight_log.csv) and the command applied from then on (cmd_step: the step of the frame
  /// that command answers; in real time the command's age is step - cmd_step).
  void Write(const TruthState& truth, const msg::ActuatorCommand& cmd, std::uint32_t step);
  void Flush();
  [[nodiscard]] long Rows() const { return rows_; }
  /// The header line (without newline), for readers and tests.
  [[nodiscard]] static std::string Header();

 private:
  std::FILE* file_ = nullptr;
  std::string line_;
  long rows_ = 0;
};

}  // namespace fsvf::vsim
