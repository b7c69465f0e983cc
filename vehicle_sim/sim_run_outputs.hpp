#pragma once
// The simulator's half of a run record, filled the same way by the FES and the vehicle_sim process:
// the truth facts the pass criteria judge (touchdown, envelope, fuel), the simulator's counters, and
// the resolved mission the run used (config.resolved.yaml + vehicle.resolved.yaml).
#include <algorithm>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "common/run/run_record.hpp"
#include "vehicle_sim/sim_mission.hpp"
#include "vehicle_sim/vehicle_simulator.hpp"

namespace fsvf::vsim {

[[nodiscard]] nlohmann::json ToJson(const SimCounters& c);
[[nodiscard]] nlohmann::json ToJson(const TruthState& t);

/// The braking certificate of the run's first propulsion fault in flight (nullopt: none), computed
/// from the state the simulator captured at it (same code in the FES and the vehicle_sim process).
[[nodiscard]] std::optional<run::BrakingBoundFacts> BrakingBoundFacts(const VehicleSimulator& sim);

/// Follows the truth over a run (call Update after every Advance).
class SimFactsTracker {
 public:
  explicit SimFactsTracker(const TruthState& initial) : initial_mass_kg_(initial.mass_kg) {}
  void Update(const TruthState& truth) {
    max_altitude_m_ = std::max(max_altitude_m_, truth.r_I_m[0]);
    ever_airborne_ |= !truth.on_ground;
  }
  /// The facts at the end of the run (touchdown from the simulator's record, if any).
  [[nodiscard]] run::SimFacts Facts(const VehicleSimulator& sim) const;

 private:
  double initial_mass_kg_;
  double max_altitude_m_ = 0.0;
  bool ever_airborne_ = false;
};

/// Adds the simulator's facts (record.sim) and counters (details.counters.simulator).
void AddSimOutputs(const VehicleSimulator& sim, const SimFactsTracker& tracker, run::RunRecord& record);

/// Writes run_dir/config.resolved.yaml (a mission file that reruns the run bit for bit) and
/// run_dir/vehicle.resolved.yaml, with the seeds in the provenance comments.
void WriteResolvedConfig(const std::filesystem::path& run_dir, const LoadedMission& loaded);

}  // namespace fsvf::vsim
