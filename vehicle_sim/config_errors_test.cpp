// Malformed vehicle and mission files (vehicle_sim/test_data/) are rejected with the exact
// "file:line:col: key: reason" message; valid files parse, including keys owned by other parsers.
#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <vector>

#include "vehicle_sim/sim_mission.hpp"
#include "common/params/vehicle_loader.hpp"

using namespace fsvf;

namespace {

const std::string kDir = std::string(FSVF_SOURCE_DIR) + "/vehicle_sim/test_data/";

std::string ErrorOf(bool vehicle, const std::string& name) {
  try {
    if (vehicle) {
      (void)LoadVehicleFile(kDir + name);
    } else {
      (void)LoadSimMission(kDir + name);
    }
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("malformed vehicle files are rejected with file:line:col: key: reason",
          "[vehicle_sim][config]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"v_missing_key.yaml", "8:3: engine.thrust_max_N: missing required key"},
      {"v_unknown_key.yaml", "11:3: engine.thrust_maximum_N: unknown key"},
      {"v_duplicate_key.yaml", "5:3: mass_wet_kg: duplicate key"},
      {"v_wrong_type.yaml", "9:17: engine.thrust_min_N: expected a number, got 'lots'"},
      {"v_nan.yaml", "13:18: engine.alpha_s_per_m: must be finite, got '.nan'"},
      {"v_inf.yaml", "17:19: engine.lever_thrust_m: must be finite, got '.inf'"},
      {"v_negative_mass.yaml",
       "3:16: mass.mass_wet_kg: value -61.600000000000001 out of range (0, inf]"},
      {"v_dry_above_wet.yaml", "4:16: mass.mass_dry_kg: dry mass 70 kg above wet mass 61.6 kg"},
      {"v_tmin_above_tmax.yaml", "9:17: engine.thrust_min_N: must be below thrust_max_N"},
      {"v_inertia_two_values.yaml",
       "5:22: mass.inertia_diag_kgm2: expected 3 numbers [Up, East, North] or [x, y, z], got 2"},
      {"v_inertia_negative.yaml", "5:28: mass.inertia_diag_kgm2: value -8 out of range (0, inf]"},
      {"v_section_not_mapping.yaml", "18:8: vanes: expected a mapping of keys to values"},
      {"v_engine_count_fraction.yaml", "8:17: engine.engine_count: expected an integer"},
      {"v_yaml_syntax.yaml", "6:11: YAML syntax error: end of sequence flow not found"},
      {"v_unknown_top_level.yaml", "28:1: colour: unknown key"},
      {"v_vane_limit_out_of_range.yaml",
       "19:23: vanes.deflection_max_deg: value 90 out of range (0, 60]"},
      {"v_empty_value.yaml", "13:3: engine.time_constant_s: has no value"},
  };
  for (const auto& [file, expected] : cases) {
    INFO(file);
    CHECK(ErrorOf(true, file) == kDir + file + ":" + expected);
  }
}

TEST_CASE("malformed mission files are rejected with file:line:col: key: reason",
          "[vehicle_sim][config]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"m_bad_fault_type.yaml",
       "23:12: faults[1].type: 'engine_fire' is not one of: thrust_range, vane_range, "
       "thrust_efficiency, engine_out"},
      {"m_fault_missing_time.yaml", "23:5: faults[1].t_s: missing required key"},
      {"m_fault_thrust_range_inverted.yaml",
       "22:50: faults[0].thrust_min_N: must be below thrust_max_N"},
      {"m_fault_unknown_key.yaml", "23:54: faults[1].thrust_max_N: unknown key"},
      {"m_unknown_top_level.yaml", "5:1: durations_s: unknown key"},
      {"m_vehicle_not_found.yaml",
       "3:10: vehicle: cannot open '" + kDir.substr(0, kDir.size() - 10) +
           "vehicles/no_such_vehicle.yaml' (path relative to the mission file)"},
      {"m_gust_zero_direction.yaml",
       "20:69: environment.wind.gusts[0].towards_I: direction must not be the zero vector"},
      {"m_profile_not_increasing.yaml",
       "28:13: open_loop.profile[1].t_s: profile times must increase strictly"},
      {"m_duplicate_pad.yaml", "14:11: pads[1].name: duplicate pad name 'takeoff'"},
      {"m_negative_duration.yaml", "4:13: duration_s: value -5 out of range (0, 1000000]"},
      {"m_bad_integrator_method.yaml", "8:11: integrator.method: 'euler' is not one of: adams, bdf"},
      {"m_bad_gnc_rate.yaml", "6:14: gnc_rate_hz: the period 1e9 / rate must be a whole number of ns"},
      {"m_duplicate_key_in_list.yaml", "27:35: thrust_N: duplicate key"},
      {"m_pad_above_ground.yaml",
       "15:12: pads[1].r_I_m: pads lie on flat ground: Up component must be 0"},
      {"m_nan_tolerance.yaml", "9:12: integrator.rel_tol: must be finite, got '.NaN'"},
      {"m_missing_vehicle_key.yaml", "1:1: vehicle: missing required key"},
      {"m_engine_out_single.yaml",
       "10:12: faults[0].type: engine_out needs a vehicle with engine_count > 1 ('dtv_single' has 1)"},
      {"m_engine_out_too_many.yaml",
       "12:12: faults[2].type: more engine_out faults than engines that can stop (3 engines, at most 2)"},
      {"m_heading_and_q.yaml", "11:16: initial.heading_deg: q_BI is given too: give one of them"},
  };
  for (const auto& [file, expected] : cases) {
    INFO(file);
    CHECK(ErrorOf(false, file) == kDir + file + ":" + expected);
  }
}

TEST_CASE("a valid mission parses, skipping flight_sw and pass_criteria", "[vehicle_sim][config]") {
  const LoadedMission lm = LoadSimMission(kDir + "valid_mission.yaml");
  const SimMissionParams& m = lm.mission;
  CHECK(m.header.name == "test_mission");
  CHECK(m.header.vehicle_path == std::string(FSVF_SOURCE_DIR) + "/config/vehicles/dtv_single.yaml");
  CHECK(lm.vehicle.name == "dtv_single");
  CHECK(lm.vehicle.mass.mass_wet_kg == 61.6);
  CHECK(m.header.pads.size() == 2);
  CHECK(m.touchdown_pad == "landing");
  REQUIRE(m.faults.size() == 2);
  CHECK(m.faults[0].type == FaultType::kThrustRange);
  CHECK(m.faults[1].vane_max_rad == Approx(10.0 * kDegToRad));
  REQUIRE(m.environment.wind.gusts.size() == 1);
  CHECK(m.environment.wind.gusts[0].towards_I == Vec3(0, -1, 0));
  CHECK(m.open_loop.profile.size() == 2);
  CHECK(m.integrator.max_num_steps == 5000);  // default recorded
  CHECK(lm.mission_root.ResolvedText().find("max_num_steps: 5000") != std::string::npos);
  CHECK(lm.mission_root.ResolvedText().find("flight_sw") == std::string::npos);
}

TEST_CASE("the project's vehicle and open-loop mission files load", "[vehicle_sim][config]") {
  const std::string root = std::string(FSVF_SOURCE_DIR) + "/config/";
  const VehicleParams single = LoadVehicleFile(root + "vehicles/dtv_single.yaml");
  const VehicleParams triple = LoadVehicleFile(root + "vehicles/dtv_triple.yaml");
  CHECK(single.mass.mass_wet_kg == 61.6);
  CHECK(triple.mass.mass_wet_kg == 126.62);
  CHECK(triple.engine.thrust_max_N == 2700.0);
  CHECK(single.vanes.deflection_max_rad == Approx(30.0 * kDegToRad));
  CHECK_NOTHROW(LoadSimMission(root + "missions/open_loop_hop.yaml"));
  CHECK_NOTHROW(LoadSimMission(root + "missions/open_loop_gust.yaml"));
}
