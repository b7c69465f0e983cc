#include "flight_sw/config/flight_sw_params.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

using namespace fsvf;
using namespace fsvf::fsw;

namespace {

// The example in docs/flight_sw.md is the test input: the documentation cannot drift from the parser.
std::string DocExample() {
  std::ifstream in(std::string(FSVF_SOURCE_DIR) + "/docs/flight_sw.md");
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string open = "```yaml\n";
  const auto a = text.find(open);
  REQUIRE(a != std::string::npos);
  const auto b = text.find("```", a + open.size());
  REQUIRE(b != std::string::npos);
  return text.substr(a + open.size(), b - a - open.size());
}

// The mission header's keys are appended (line numbers of the text stay), and the text stands in for
// a file of config/missions/ so that its vehicle path resolves.
FlightSwParams Parse(const std::string& yaml) {
  const std::string header = "\nname: test\nvehicle: ../vehicles/dtv_single.yaml\nduration_s: 60\n";
  ConfigNode root = ConfigNode::LoadString(yaml + header, "mission.yaml");
  const MissionHeader h =
      ParseMissionHeader(root, std::string(FSVF_SOURCE_DIR) + "/config/missions/mission.yaml");
  return ParseMissionFlightSw(root, h);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    (void)Parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  REQUIRE(i != std::string::npos);
  return s.replace(i, from.size(), to);
}

}  // namespace

TEST_CASE("The documented flight_sw example parses into the expected parameters",
          "[fsw_config]") {
  const FlightSwParams p = Parse(DocExample());
  CHECK(p.gnc_rate_hz == 100.0);
  CHECK(p.period_ns == 10'000'000);
  CHECK(p.control.period_s == Approx(0.01));
  CHECK(p.engine_start_time_ns == 1'000'000'000);
  CHECK(p.startup_timeout_ns == 10'000'000'000);
  CHECK_FALSE(p.inject_solver_failure);
  CHECK_FALSE(p.has_shutdown_command);
  REQUIRE(p.targets.pads.size() == 3);
  CHECK(p.targets.pads[1].name == "landing");
  CHECK(p.targets.pads[1].r_I_m.isApprox(Vec3(0, -100, 50)));
  CHECK(p.targets.takeoff_pad == 0);
  CHECK(p.targets.landing_pad == 1);
  CHECK(p.targets.has_ascent);
  CHECK(p.targets.ascent_r_I_m.isApprox(Vec3(100, -50, 25)));
  CHECK(p.targets.abort_pads == std::vector<int>{0, 2});
  REQUIRE(p.targets.retargets.size() == 1);
  CHECK(p.targets.retargets[0].t_ns == 25'000'000'000);
  CHECK(p.targets.retargets[0].pad_index == 2);
  CHECK(p.replan.planning_lead_s == 0.5);
  CHECK(p.guidance.solver.nodes == 30);
  CHECK(p.guidance.glide_slope_rad == Approx(30.0 * kDegToRad));
  CHECK(p.control.tilt_max_rad == Approx(25.0 * kDegToRad));
  CHECK(p.takeoff.end_altitude_m == 4.5);
  CHECK(p.landing.start_altitude_m == 4.0);
}

TEST_CASE("Optional keys take their defaults; the injection and shutdown times are read",
          "[fsw_config]") {
  const FlightSwParams p = Parse(R"(
pads: [{name: pad, r_I_m: [0, 0, 0]}]
flight_sw:
  inject_solver_failure_at_s: 40
  shutdown_command_at_s: 90
  targets: {landing_pad: pad}
)");
  CHECK(p.gnc_rate_hz == 100.0);
  CHECK(p.inject_solver_failure);
  CHECK(p.inject_solver_failure_ns == 40'000'000'000);
  CHECK(p.has_shutdown_command);
  CHECK(p.shutdown_command_ns == 90'000'000'000);
  CHECK_FALSE(p.targets.has_ascent);
  CHECK(p.targets.abort_pads.empty());
  CHECK(p.takeoff.climb_rate_mps == 3.0);
}

TEST_CASE("Bad flight_sw input is rejected with file:line:col, key and reason", "[fsw_config]") {
  const std::string ok = DocExample();
  SECTION("unknown key") {
    const std::string e = ErrorOf(Replace(ok, "  idle_time_s: 5.0", "  idle_time_s: 5.0\n  idle_tme_s: 3"));
    CHECK_THAT(e, Catch::Contains("mission.yaml:10:3: flight_sw.idle_tme_s: unknown key"));
  }
  SECTION("unknown pad name") {
    const std::string e = ErrorOf(Replace(ok, "landing_pad: landing", "landing_pad: nowhere"));
    CHECK_THAT(e, Catch::Contains("flight_sw.targets.landing_pad: unknown pad 'nowhere'"));
    CHECK_THAT(e, Catch::Matches("mission.yaml:[0-9]+:[0-9]+: .*"));
  }
  SECTION("retargets out of order") {
    const std::string e = ErrorOf(
        Replace(ok, "retargets: [{t_s: 25.0, pad: abort_west}]",
                "retargets: [{t_s: 25.0, pad: abort_west}, {t_s: 20.0, pad: landing}]"));
    CHECK_THAT(e, Catch::Contains("retargets[1].t_s: retargets must be in increasing time order"));
  }
  SECTION("unknown key in the control sub-section (control's parser)") {
    const std::string e = ErrorOf(Replace(ok, "drag_feedforward: true", "drag_feedfwd: true"));
    CHECK_THAT(e, Catch::Contains("flight_sw.control.drag_feedfwd: unknown key"));
  }
  SECTION("missing landing pad") {
    const std::string e = ErrorOf(Replace(ok, "    landing_pad: landing\n", ""));
    CHECK_THAT(e, Catch::Contains("flight_sw.targets.landing_pad: missing required key"));
  }
  SECTION("duplicate pad names") {
    const std::string e = ErrorOf(Replace(ok, "{name: abort_west", "{name: landing"));
    CHECK_THAT(e, Catch::Contains("duplicate pad name 'landing'"));
  }
  SECTION("grid nodes: the solver's range, not a wider one (401 was accepted, then the solver threw: exit 3)") {
    CHECK_THAT(ErrorOf(Replace(ok, "nodes: 30", "nodes: 401")),
               Catch::Contains("flight_sw.guidance.nodes: value 401 out of range"));
    CHECK_THAT(ErrorOf(Replace(ok, "nodes: 30", "nodes: 2")), Catch::Contains("flight_sw.guidance.nodes: value 2 out of range"));
    CHECK(Parse(Replace(ok, "nodes: 30", "nodes: 400")).guidance.solver.nodes == 400);
  }
  SECTION("negative lead time") {
    const std::string e = ErrorOf(Replace(ok, "planning_lead_s: 0.5", "planning_lead_s: -1"));
    CHECK_THAT(e, Catch::Contains("flight_sw.replan.planning_lead_s: value -1 out of range"));
  }
  SECTION("descent thrust reserve out of [0, 0.5)") {
    CHECK_THAT(ErrorOf(Replace(ok, "descent_thrust_reserve: 0.0", "descent_thrust_reserve: 0.5")),
               Catch::Contains("flight_sw.guidance.descent_thrust_reserve: value 0.5 out of range"));
    CHECK_THAT(ErrorOf(Replace(ok, "descent_thrust_reserve: 0.0", "descent_thrust_reserve: -0.25")),
               Catch::Contains("flight_sw.guidance.descent_thrust_reserve: value -0.25 out of range"));
    CHECK(Parse(Replace(ok, "descent_thrust_reserve: 0.0", "descent_thrust_reserve: 0.3"))
              .guidance.descent_thrust_reserve == 0.3);
  }
  SECTION("ascent target below ground") {
    const std::string e = ErrorOf(Replace(ok, "r_I_m: [100, -50, 25]", "r_I_m: [-1, -50, 25]"));
    CHECK_THAT(e, Catch::Contains("ascent.r_I_m: ascent target must be above ground"));
  }
  // Defect 6: an ascent target below the height where landing guidance takes over made the descent
  // start inside landing guidance (the vehicle landed vertically ~60 m off the pad).
  SECTION("ascent target below the landing guidance altitude") {
    const std::string yaml = Replace(Replace(ok, "start_altitude_m: 4.0", "start_altitude_m: 30.0"),
                                     "r_I_m: [100, -50, 25]", "r_I_m: [25, -50, 25]");
    const std::string e = ErrorOf(yaml);
    CHECK_THAT(e, Catch::Matches("mission.yaml:[0-9]+:[0-9]+: flight_sw.targets.ascent.r_I_m: ascent "
                                 "target Up 25 m must be above the altitude where landing guidance "
                                 "takes over \\(30 m over pad 'landing'.*"));
    // The one the defect report flew: 3 m, under the default 4 m (and the 4.5 m takeoff end).
    CHECK_THAT(ErrorOf(Replace(ok, "r_I_m: [100, -50, 25]", "r_I_m: [3, -50, 25]")),
               Catch::Contains("ascent.r_I_m: ascent target Up 3 m must be above the altitude where "
                               "landing guidance takes over (4 m over pad 'landing'"));
  }
  SECTION("ascent target at the end of takeoff guidance") {
    const std::string e = ErrorOf(Replace(ok, "r_I_m: [100, -50, 25]", "r_I_m: [4.5, -50, 25]"));
    CHECK_THAT(e, Catch::Contains("ascent.r_I_m: ascent target Up 4.5 m must be above the end of "
                                  "takeoff guidance (4.5 m"));
  }
  SECTION("the edge: just above the landing guidance altitude is accepted") {
    const std::string yaml = Replace(Replace(ok, "start_altitude_m: 4.0", "start_altitude_m: 30.0"),
                                     "r_I_m: [100, -50, 25]", "r_I_m: [30.000000000000004, -50, 25]");
    CHECK_FALSE(ErrorOf(Replace(yaml, "30.000000000000004", "30")).empty());
    CHECK(ErrorOf(yaml).empty());
  }
}

TEST_CASE("The documented example states the defaults (except its targets)", "[fsw_config]") {
  const FlightSwParams doc = Parse(DocExample());
  const FlightSwParams def = Parse("flight_sw:\n  targets: {landing_pad: takeoff}\n");
  CHECK(doc.engine_start_time_ns == def.engine_start_time_ns);
  CHECK(doc.startup_timeout_ns == def.startup_timeout_ns);
  CHECK(doc.idle_time_ns == def.idle_time_ns);
  CHECK(doc.takeoff.climb_rate_mps == def.takeoff.climb_rate_mps);
  CHECK(doc.takeoff.end_altitude_m == def.takeoff.end_altitude_m);
  CHECK(doc.landing.descent_rate_mps == def.landing.descent_rate_mps);
  CHECK(doc.landing.start_altitude_m == def.landing.start_altitude_m);
  CHECK(doc.landing.emergency_descent_rate_mps == def.landing.emergency_descent_rate_mps);
  CHECK(doc.replan.planning_lead_s == def.replan.planning_lead_s);
  CHECK(doc.replan.tracking_error_r_m == def.replan.tracking_error_r_m);
  CHECK(doc.replan.tracking_error_v_mps == def.replan.tracking_error_v_mps);
  CHECK(doc.replan.min_interval_s == def.replan.min_interval_s);
  CHECK(doc.replan.min_remaining_s == def.replan.min_remaining_s);
  CHECK(doc.replan.thrust_change_fraction == def.replan.thrust_change_fraction);
  CHECK(doc.replan.late_plan_max_s == def.replan.late_plan_max_s);
  CHECK(doc.replan.first_plan_retries == def.replan.first_plan_retries);
  const GuidanceParams& a = doc.guidance;
  const GuidanceParams& b = def.guidance;
  CHECK(a.solver.nodes == b.solver.nodes);
  CHECK(a.solver.deadline_s == b.solver.deadline_s);
  CHECK(a.solver.max_iterations == b.solver.max_iterations);
  CHECK(a.lambda1 == b.lambda1);
  CHECK(a.lambda2 == b.lambda2);
  CHECK(a.glide_slope_rad == Approx(b.glide_slope_rad));
  CHECK(a.v_max_mps == b.v_max_mps);
  CHECK(a.r_tol_m == b.r_tol_m);
  CHECK(a.v_tol_mps == b.v_tol_mps);
  CHECK(a.tilt_max_rad == Approx(b.tilt_max_rad));
  CHECK(a.tf_min_s == b.tf_min_s);
  CHECK(a.tf_max_s == b.tf_max_s);
  CHECK(a.descent_final_altitude_m == b.descent_final_altitude_m);
  CHECK(a.descent_final_speed_mps == b.descent_final_speed_mps);
  CHECK(a.descent_thrust_reserve == b.descent_thrust_reserve);
  CHECK(doc.control.tilt_max_rad == Approx(def.control.tilt_max_rad));
  // No pads list: the simulator's default, one takeoff pad at the origin.
  REQUIRE(def.targets.pads.size() == 1);
  CHECK(def.targets.pads[0].name == "takeoff");
}
