#include "vehicle_sim/sim_run_outputs.hpp"

#include "vehicle_sim/run_folder.hpp"

namespace fsvf::vsim {

run::SimFacts SimFactsTracker::Facts(const VehicleSimulator& sim) const {
  run::SimFacts f;
  f.ever_airborne = ever_airborne_;
  f.max_altitude_m = max_altitude_m_;
  f.initial_mass_kg = initial_mass_kg_;
  f.final_mass_kg = sim.Truth().mass_kg;
  if (const auto& td = sim.Touchdown()) {
    f.touchdown = run::TouchdownFacts{.t_s = td->t_s,
                                      .r_I_m = td->r_I_m,
                                      .v_I_mps = td->v_I_mps,
                                      .vertical_speed_mps = td->vertical_speed_mps,
                                      .tilt_deg = td->tilt_rad * kRadToDeg,
                                      .rate_norm_dps = td->rate_norm_radps * kRadToDeg,
                                      .mass_kg = td->mass_kg};
    f.final_mass_kg = td->mass_kg;
  }
  return f;
}

void AddSimOutputs(const VehicleSimulator& sim, const SimFactsTracker& tracker, run::RunRecord& record) {
  record.sim = tracker.Facts(sim);
  record.sim_time_s = NsToSeconds(sim.Now());
  record.details["counters"]["simulator"] = ToJson(sim.Counters());
}

}  // namespace fsvf::vsim
