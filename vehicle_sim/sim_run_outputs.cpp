#include "vehicle_sim/sim_run_outputs.hpp"

#include "common/config/resolved_config.hpp"
#include "vehicle_sim/braking_bound.hpp"

namespace fsvf::vsim {
namespace {
nlohmann::json Vec(const Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

const char* FaultKind(FaultType t) {
  switch (t) {
    case FaultType::kThrustRange: return "thrust_range";
    case FaultType::kVaneRange: return "vane_range";
    case FaultType::kThrustEfficiency: return "thrust_efficiency";
    case FaultType::kEngineOut: return "engine_out";
  }
  return "?";
}
}  // namespace

std::optional<run::BrakingBoundFacts> BrakingBoundFacts(const VehicleSimulator& sim) {
  const auto& pf = sim.PropulsionFault();
  if (!pf) return std::nullopt;
  const BrakingBound b = ComputeBrakingBound(pf->t_s, pf->x, pf->input, sim.Model());
  run::BrakingBoundFacts f;
  f.t_fault_s = b.t_fault_s;
  f.fault_kind = FaultKind(pf->type);
  f.height_m = b.height_m;
  f.v_up_mps = b.v_up_mps;
  f.mass_kg = b.mass_kg;
  f.thrust_N = b.thrust_N;
  f.thrust_max_N = b.thrust_max_N;
  f.weight_N = b.weight_N;
  f.soft_speed_mps = b.soft_speed_mps;
  f.min_touchdown_speed_mps = b.min_touchdown_speed_mps;
  f.soft_at_height_m = b.soft_at_height_m;
  f.capped = b.capped;
  return f;
}

nlohmann::json ToJson(const SimCounters& c) {
  return {{"advances", c.advances},
          {"rhs_evals", c.rhs_evals},
          {"cvode_steps", c.cvode_steps},
          {"reinits", c.reinits},
          {"reinits_skipped", c.reinits_skipped},
          {"error_test_failures", c.error_test_failures},
          {"root_events", c.root_events},
          {"integration_failures", c.integration_failures},
          {"rk4_fallback_steps", c.rk4_fallback_steps},
          {"invalid_commands", c.invalid_commands},
          {"invalid_times", c.invalid_times},
          {"faults_applied", c.faults_applied},
          {"touchdowns", c.touchdowns},
          {"liftoffs", c.liftoffs},
          {"missed_touchdowns", c.missed_touchdowns},
          {"liftoff_bounces", c.liftoff_bounces}};
}

nlohmann::json ToJson(const TruthState& t) {
  return {{"t_s", NsToSeconds(t.t_ns)},
          {"mass_kg", t.mass_kg},
          {"r_I_m", Vec(t.r_I_m)},
          {"v_I_mps", Vec(t.v_I_mps)},
          {"q_BI", nlohmann::json::array({t.q_BI[0], t.q_BI[1], t.q_BI[2], t.q_BI[3]})},
          {"w_B_radps", Vec(t.w_B_radps)},
          {"thrust_N", t.thrust_N},
          {"tilt_deg", t.tilt_rad * kRadToDeg},
          {"engine_state", static_cast<int>(t.engine_state)},
          {"on_ground", t.on_ground},
          {"fuel_used_kg", t.fuel_used_kg}};
}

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
  f.braking_bound = BrakingBoundFacts(sim);
  return f;
}

void AddSimOutputs(const VehicleSimulator& sim, const SimFactsTracker& tracker, run::RunRecord& record) {
  record.sim = tracker.Facts(sim);
  record.sim_time_s = NsToSeconds(sim.Now());
  record.details["counters"]["simulator"] = ToJson(sim.Counters());
}

void WriteResolvedConfig(const std::filesystem::path& run_dir, const LoadedMission& loaded) {
  ResolvedProvenance p;
  p.seeds = {{"mission", loaded.mission.header.seed},
             {"sensors", SensorSeed(loaded.mission.header.seed)},
             {"turbulence", TurbulenceSeed(loaded.mission.header.seed)}};
  WriteResolvedMission(run_dir, loaded.mission_root, loaded.vehicle_root, p);
}

}  // namespace fsvf::vsim
