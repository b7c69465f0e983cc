// The verdict of a flight against its mission's pass criteria: every criterion can fail on its own.
#include <cmath>

#include <catch2/catch.hpp>

#include "facility/verdict/pass_criteria.hpp"

using fsvf::ConfigError;
using fsvf::ConfigNode;
using namespace fsvf::facility;

namespace {

PassCriteria Parse(const std::string& yaml) {
  ConfigNode n = ConfigNode::LoadString(yaml, "criteria.yaml");
  return ParsePassCriteria(n);
}

// A nominal landing that meets the default criteria (1 m, 0.5 +/- 0.1 m/s, 5 deg, 10 deg/s).
FlightFacts GoodLanding() {
  FlightFacts f;
  f.touched_down = true;
  f.ever_airborne = true;
  f.max_altitude_m = 100;
  f.touchdown_pad = "landing";
  f.landing_error_m = 0.2;
  f.touchdown_vz_mps = 0.5;
  f.tilt_deg = 1.0;
  f.rate_norm_dps = 2.0;
  f.plans_applied = 2;
  f.plan_reasons = {"first_plan", "phase_change"};
  f.final_mode = -1;
  return f;
}

}  // namespace

TEST_CASE("A nominal landing passes and each violated limit fails on its own", "[fes][pass_criteria]") {
  const PassCriteria c = Parse("expect: landing\nrequired_plan_reasons: [first_plan, phase_change]\n");
  CHECK(Evaluate(c, GoodLanding()).pass);

  auto fails = [&](auto mutate) {
    FlightFacts f = GoodLanding();
    mutate(f);
    const Verdict v = Evaluate(c, f);
    return !v.pass && v.failures.size() == 1;
  };
  CHECK(fails([](FlightFacts& f) { f.landing_error_m = 1.01; }));
  CHECK(fails([](FlightFacts& f) { f.touchdown_vz_mps = 0.61; }));
  CHECK(fails([](FlightFacts& f) { f.touchdown_vz_mps = 0.39; }));
  CHECK(fails([](FlightFacts& f) { f.tilt_deg = 5.1; }));
  CHECK(fails([](FlightFacts& f) { f.rate_norm_dps = 10.5; }));
  CHECK(fails([](FlightFacts& f) { f.plan_reasons = {"first_plan", "tracking_error"}; }));
  CHECK(fails([](FlightFacts& f) { f.emergency = true; }));
  CHECK(fails([](FlightFacts& f) { f.min_error_used = true; }));
  // Limits are inclusive: exactly at the bound passes.
  FlightFacts edge = GoodLanding();
  edge.landing_error_m = 1.0;
  edge.touchdown_vz_mps = 0.59;
  CHECK(Evaluate(c, edge).pass);
  FlightFacts none = GoodLanding();
  none.touched_down = false;
  CHECK_FALSE(Evaluate(c, none).pass);
}

TEST_CASE("Emergency, min-error and no-takeoff outcomes require what they name", "[fes][pass_criteria]") {
  const PassCriteria e = Parse("expect: emergency_landing\nlanding_pad: abort_west\n");
  FlightFacts f = GoodLanding();
  f.touchdown_pad = "abort_west";
  CHECK_FALSE(Evaluate(e, f).pass);  // no emergency declared
  f.emergency = true;
  CHECK(Evaluate(e, f).pass);

  const PassCriteria m = Parse("expect: min_error_landing\nlanding_error_max_m: 25\n");
  FlightFacts g = GoodLanding();
  g.landing_error_m = 9.4;
  CHECK_FALSE(Evaluate(m, g).pass);  // min-error guidance not used
  g.min_error_used = true;
  CHECK(Evaluate(m, g).pass);
  g.landing_error_m = 26;
  CHECK_FALSE(Evaluate(m, g).pass);

  const PassCriteria n = Parse("expect: no_takeoff\n");
  FlightFacts idle;
  idle.final_mode = 4;
  idle.max_altitude_m = 0.0;
  CHECK(Evaluate(n, idle).pass);
  idle.max_altitude_m = 0.06;
  CHECK_FALSE(Evaluate(n, idle).pass);
  idle.max_altitude_m = 0.0;
  idle.final_mode = 2;
  CHECK_FALSE(Evaluate(n, idle).pass);
}

TEST_CASE("Bad pass criteria are rejected with file:line:col", "[fes][pass_criteria]") {
  CHECK_THROWS_AS(Parse("expect: landed\n"), ConfigError);
  CHECK_THROWS_AS(Parse("expect: landing\ntilt_max_deg: 95\n"), ConfigError);
  CHECK_THROWS_AS(Parse("expect: landing\nrequired_plan_reasons: [gust]\n"), ConfigError);
  try {
    (void)Parse("expect: landing\nlanding_error_max: 1\n");
    FAIL("unknown key accepted");
  } catch (const ConfigError& err) {
    CHECK_THAT(err.what(), Catch::Contains("criteria.yaml:2:"));
  }
}

TEST_CASE("A touchdown beside the criteria's pad fails even within the error bound", "[verdict]") {
  const PassCriteria c = Parse("expect: landing\nlanding_pad: retarget\n");
  FlightFacts f = GoodLanding();
  f.touchdown_pad = "landing";  // the closest pad is another one
  const Verdict v = Evaluate(c, f);
  CHECK_FALSE(v.pass);
  REQUIRE(v.failures.size() == 1);
  CHECK_THAT(v.failures[0], Catch::Contains("nearest pad landing"));
  f.touchdown_pad = "retarget";
  CHECK(Evaluate(c, f).pass);
}

TEST_CASE("The touchdown-speed bound is inclusive to the last bit", "[verdict]") {
  // 0.5 and 0.125 are binary-exact, so 0.625 - 0.5 == 0.125 exactly: on the bound passes, one ulp
  // beyond fails (a `>=` instead of `>` in the check fails the first CHECK).
  const PassCriteria c = Parse("expect: landing\ntouchdown_vz_mps: 0.5\ntouchdown_vz_tol_mps: 0.125\n");
  FlightFacts f = GoodLanding();
  f.touchdown_vz_mps = 0.625;
  CHECK(Evaluate(c, f).pass);
  f.touchdown_vz_mps = 0.375;
  CHECK(Evaluate(c, f).pass);
  f.touchdown_vz_mps = std::nextafter(0.625, 1.0);
  CHECK_FALSE(Evaluate(c, f).pass);
  f.touchdown_vz_mps = std::nextafter(0.375, 0.0);
  CHECK_FALSE(Evaluate(c, f).pass);
}

TEST_CASE("Joined facts measure to the criteria's pad and say nothing without a touchdown", "[verdict]") {
  const PassCriteria c = Parse("expect: landing\nlanding_pad: landing\n");
  const std::vector<fsvf::PadParams> pads = {{"takeoff", {0, 0, 0}}, {"landing", {0, -100, 50}}};
  fsvf::run::SimFacts sim;
  sim.initial_mass_kg = 61.6;
  sim.final_mass_kg = 60.0;
  sim.touchdown = fsvf::run::TouchdownFacts{40.0, {0.2, -97.0, 54.0}, {-0.5, 0, 0}, -0.5, 1.0, 2.0, 60.0};
  fsvf::run::FswFacts fsw;
  fsw.plans = {{1, 0.0, true, "min_fuel", "first_plan", 9.0, 12},
               {2, 30.0, false, "infeasible", "phase_change", 50.0, 200}};
  const FlightFacts f = JoinFacts(c, pads, sim, fsw);
  REQUIRE(f.landing_error_m.has_value());
  CHECK(*f.landing_error_m == Approx(5.0).epsilon(1e-12));  // 3-4-5 in East-North
  CHECK(f.touchdown_pad == std::optional<std::string>("landing"));
  CHECK(*f.touchdown_vz_mps == 0.5);
  CHECK(*f.fuel_used_kg == Approx(1.6));
  CHECK(f.plans_applied == 1);  // the failed plan does not count
  CHECK(f.plan_reasons == std::vector<std::string>{"first_plan"});

  sim.touchdown.reset();
  const FlightFacts g = JoinFacts(c, pads, sim, fsw);
  CHECK_FALSE(g.touched_down);
  CHECK_FALSE(g.landing_error_m.has_value());
  CHECK_FALSE(g.touchdown_pad.has_value());
  const Verdict v = Evaluate(c, g);
  CHECK_FALSE(v.pass);
  CHECK(v.failures == std::vector<std::string>{"no touchdown"});
}
