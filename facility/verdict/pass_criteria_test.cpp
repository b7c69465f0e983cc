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
  CHECK(fails([](FlightFacts& f) {
    f.min_error_used = true;  // a min-error plan that missed the pad declared it unreachable
    f.declared_infeasibility = "unreachable";
  }));
  // A min-error plan that reached the pad (the glide-cone fallback) is a landing on it: 33 of 2576
  // campaign rows failed on "unexpected min-landing-error guidance" 0.1-13 cm from the pad.
  FlightFacts reached = GoodLanding();
  reached.min_error_used = true;
  CHECK(Evaluate(c, reached).pass);
  // Limits are inclusive: exactly at the bound passes.
  FlightFacts edge = GoodLanding();
  edge.landing_error_m = 1.0;
  edge.touchdown_vz_mps = 0.59;
  CHECK(Evaluate(c, edge).pass);
  FlightFacts none = GoodLanding();
  none.touched_down = false;
  CHECK_FALSE(Evaluate(c, none).pass);
}

TEST_CASE("min_plans_applied: fewer plans than required fail, as many pass", "[fes][pass_criteria]") {
  const PassCriteria c = Parse("expect: landing\nmin_plans_applied: 3\n");
  FlightFacts f = GoodLanding();
  f.plans_applied = 3;
  CHECK(Evaluate(c, f).pass);
  f.plans_applied = 2;
  const Verdict v = Evaluate(c, f);
  CHECK_FALSE(v.pass);
  REQUIRE(v.failures.size() == 1);
  CHECK(v.failures[0] == "2 plans applied, at least 3 required");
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

namespace {

// A mission that cannot be flown (thrust below weight), declared at 33.2 s, touchdown at 40 s.
FlightFacts DeclaredFlight(const char* why = "thrust_below_weight") {
  FlightFacts f = GoodLanding();
  f.landing_error_m = 12.0;   // not judged: the mission could not be flown
  f.touchdown_vz_mps = 7.5;
  f.touchdown_t_s = 40.0;
  f.declared_infeasibility = why;
  f.declared_at_s = 33.2;
  f.safe_action = "vertical_landing";
  return f;
}

}  // namespace

TEST_CASE("Declared infeasibility: passes when the expected reason is declared in time with a safe action",
          "[fes][pass_criteria]") {
  const PassCriteria c = Parse("expect: declared_infeasible\ninfeasibility: thrust_below_weight\n");
  CHECK(c.expect == ExpectedOutcome::kDeclaredInfeasible);
  CHECK(c.infeasibility == "thrust_below_weight");
  const Verdict ok = Evaluate(c, DeclaredFlight());
  CHECK(ok.pass);
  REQUIRE(ok.declared_infeasibility.has_value());
  CHECK(*ok.declared_infeasibility == "thrust_below_weight");

  // An undeclared crash of an infeasible mission is a failure, in words.
  FlightFacts crash = DeclaredFlight();
  crash.declared_infeasibility.reset();
  crash.declared_at_s.reset();
  crash.safe_action.reset();
  const Verdict undeclared = Evaluate(c, crash);
  CHECK_FALSE(undeclared.pass);
  REQUIRE(undeclared.failures.size() == 1);
  CHECK_THAT(undeclared.failures[0], Catch::Contains("none was declared (undeclared touchdown at 7.500 m/s)"));
  // Another reason, or no safe action, fails.
  CHECK_FALSE(Evaluate(c, DeclaredFlight("fuel_short")).pass);
  FlightFacts no_action = DeclaredFlight();
  no_action.safe_action = "";
  CHECK_FALSE(Evaluate(c, no_action).pass);
  // In time: strictly before the touchdown (binary-exact edge).
  FlightFacts at_touchdown = DeclaredFlight();
  at_touchdown.declared_at_s = 40.0;
  CHECK_FALSE(Evaluate(c, at_touchdown).pass);
  at_touchdown.declared_at_s = std::nextafter(40.0, 0.0);
  CHECK(Evaluate(c, at_touchdown).pass);
  // declare_by_s is inclusive.
  const PassCriteria by = Parse("expect: declared_infeasible\ninfeasibility: thrust_below_weight\ndeclare_by_s: 33.25\n");
  FlightFacts edge = DeclaredFlight();
  edge.declared_at_s = 33.25;
  CHECK(Evaluate(by, edge).pass);
  edge.declared_at_s = std::nextafter(33.25, 34.0);
  CHECK_FALSE(Evaluate(by, edge).pass);
  // No touchdown (flight termination, the run ended in the air): declared suffices.
  FlightFacts terminated = DeclaredFlight("min_thrust_above_weight");
  terminated.touched_down = false;
  terminated.touchdown_t_s.reset();
  terminated.safe_action = "flight_termination";
  CHECK(Evaluate(Parse("expect: declared_infeasible\ninfeasibility: min_thrust_above_weight\n"), terminated).pass);
}

TEST_CASE("A feasible mission that declares infeasibility, or crashes, fails", "[fes][pass_criteria]") {
  const PassCriteria c = Parse("expect: landing\n");
  FlightFacts f = GoodLanding();
  f.declared_infeasibility = "thrust_below_weight";
  f.declared_at_s = 20.0;
  const Verdict v = Evaluate(c, f);
  CHECK_FALSE(v.pass);
  CHECK_THAT(v.failures[0], Catch::Contains("declared infeasible (thrust_below_weight) at 20.00 s"));
  FlightFacts crash = GoodLanding();
  crash.touchdown_vz_mps = 11.0;
  CHECK_FALSE(Evaluate(c, crash).pass);
  CHECK_FALSE(Evaluate(c, crash).declared_infeasibility.has_value());
}

TEST_CASE("infeasibility and declare_by_s only with expect: declared_infeasible; the reason is checked",
          "[fes][pass_criteria]") {
  auto error = [](const std::string& yaml) -> std::string {
    try {
      (void)Parse(yaml);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  CHECK_THAT(error("expect: landing\ninfeasibility: fuel_short\n"),
             Catch::Contains("criteria.yaml:2:16: infeasibility: only with expect: declared_infeasible"));
  CHECK_THAT(error("expect: declared_infeasible\ninfeasibility: too_heavy\n"), Catch::Contains("infeasibility"));
  CHECK_THAT(error("expect: declared_infeasible\n"), Catch::Contains("infeasibility"));
}

TEST_CASE("The outcome in words: pass, declared and handled, fail", "[fes][pass_criteria]") {
  fsvf::run::RunRecord r;
  r.verdict = Evaluate(Parse("expect: declared_infeasible\ninfeasibility: thrust_below_weight\n"), DeclaredFlight());
  CHECK(fsvf::run::OutcomeText(r) == "infeasible, declared and handled: thrust_below_weight");
  CHECK(fsvf::run::VerdictText(r) == "PASS");
  CHECK_THAT(OneLineSummary(r), Catch::Contains("infeasible, declared and handled: thrust_below_weight"));
  FlightFacts late = GoodLanding();
  late.landing_error_m = 1.5;
  r.verdict = Evaluate(Parse("expect: landing\n"), late);
  CHECK(fsvf::run::OutcomeText(r) == "fail: landing error 1.500 m > 1.000 m (pad landing)");
  CHECK_THAT(OneLineSummary(r), Catch::Contains("fail: landing error 1.500 m"));
  r.verdict = Evaluate(Parse("expect: landing\n"), GoodLanding());
  CHECK(fsvf::run::OutcomeText(r) == "pass");
}

// Defect 8: fuel_short is "handled" only if its vertical landing lands: with safe_touchdown the
// touchdown limits are judged for a declared mission (a tank run dry after a late declaration falls).
TEST_CASE("Declared infeasibility with safe_touchdown: the safe landing must be soft and upright",
          "[verdict][pass_criteria]") {
  const PassCriteria c = Parse(
      "expect: declared_infeasible\ninfeasibility: fuel_short\nsafe_touchdown: true\n"
      "touchdown_vz_mps: 0.5\ntouchdown_vz_tol_mps: 0.125\n");
  CHECK(c.safe_touchdown);
  FlightFacts f = DeclaredFlight("fuel_short");
  f.landing_error_m = 335.0;  // where it was: not judged
  f.touchdown_vz_mps = 0.625;  // binary-exact edge: inclusive
  CHECK(Evaluate(c, f).pass);
  f.touchdown_vz_mps = std::nextafter(0.625, 1.0);
  const Verdict hard = Evaluate(c, f);
  CHECK_FALSE(hard.pass);
  REQUIRE(hard.failures.size() == 1);
  CHECK_THAT(hard.failures[0], Catch::Contains("safe action: touchdown vertical speed"));
  // The 70774fd crash: declared or not, 42.7 m/s is no safe landing.
  f.touchdown_vz_mps = 42.7;
  CHECK_FALSE(Evaluate(c, f).pass);
  f.touchdown_vz_mps = 0.5;
  f.tilt_deg = 5.5;
  CHECK_FALSE(Evaluate(c, f).pass);
  f.tilt_deg = 1.0;
  f.touched_down = false;
  f.touchdown_vz_mps.reset();
  f.touchdown_t_s.reset();
  CHECK(Evaluate(c, f).failures == std::vector<std::string>{"safe action: no touchdown"});
  // Without the key a declared mission's touchdown is not judged (thrust_below_weight lands hard).
  FlightFacts hard_landing = DeclaredFlight("fuel_short");
  CHECK(Evaluate(Parse("expect: declared_infeasible\ninfeasibility: fuel_short\n"), hard_landing).pass);
  CHECK_FALSE(Evaluate(c, hard_landing).pass);
  CHECK(ToJson(c)["safe_touchdown"] == true);
  // Only with expect: declared_infeasible.
  CHECK_THROWS_WITH(Parse("expect: landing\nsafe_touchdown: true\n"),
                    Catch::Contains("criteria.yaml:2:17: safe_touchdown: only with expect: declared_infeasible"));
}

namespace {

// The truth's certificate of a late thrust loss: from 3 m at 4 m/s, ideal braking hits at 2.5 m/s.
fsvf::run::BrakingBoundFacts HardBound() {
  fsvf::run::BrakingBoundFacts b;
  b.t_fault_s = 30.0;
  b.fault_kind = "thrust_range";
  b.height_m = 3.0;
  b.v_up_mps = -4.0;
  b.mass_kg = 60.0;
  b.thrust_N = 500.0;
  b.thrust_max_N = 620.0;
  b.weight_N = 588.4;
  b.soft_speed_mps = 0.6;
  b.min_touchdown_speed_mps = 2.5;
  return b;
}

// The flight declared cannot_brake 0.4 s after the fault and landed vertically at 3.1 m/s, 9 m off the pad.
FlightFacts DeclaredCannotBrake() {
  FlightFacts f = GoodLanding();
  f.braking_bound = HardBound();
  f.declared_infeasibility = "cannot_brake";
  f.declared_at_s = 30.4;
  f.safe_action = "vertical_landing";
  f.touchdown_t_s = 31.5;
  f.touchdown_vz_mps = 3.1;
  f.landing_error_m = 9.0;
  f.touchdown_pad = "abort";
  return f;
}

bool FailsWith(const Verdict& v, const std::string& text) {
  if (v.pass) return false;
  for (const auto& s : v.failures) {
    if (s.find(text) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("cannot_brake: allow_cannot_brake only with expect: landing, its figures only with it",
          "[verdict][pass_criteria][cannot_brake]") {
  const PassCriteria c = Parse("expect: landing\nallow_cannot_brake: true\n");
  CHECK(c.allow_cannot_brake);
  CHECK(c.cannot_brake_declare_within_s == 1.0);
  CHECK(c.cannot_brake_speed_margin_mps == 1.0);
  const PassCriteria d =
      Parse("expect: landing\nallow_cannot_brake: true\ncannot_brake_declare_within_s: 0.5\n"
            "cannot_brake_speed_margin_mps: 0.25\n");
  CHECK(d.cannot_brake_declare_within_s == 0.5);
  CHECK(d.cannot_brake_speed_margin_mps == 0.25);
  CHECK_FALSE(Parse("expect: landing\n").allow_cannot_brake);
  CHECK_THROWS_WITH(Parse("expect: emergency_landing\nallow_cannot_brake: true\n"),
                    Catch::Contains("criteria.yaml:2:") && Catch::Contains("allow_cannot_brake: only with expect: landing"));
  CHECK_THROWS_WITH(Parse("expect: landing\ncannot_brake_speed_margin_mps: 1\n"),
                    Catch::Contains("cannot_brake_speed_margin_mps: only with allow_cannot_brake: true"));
  CHECK_THROWS_WITH(Parse("expect: declared_infeasible\ninfeasibility: fuel_short\nallow_cannot_brake: false\n"),
                    Catch::Contains("only with expect: landing"));
  CHECK_THROWS_AS(Parse("expect: landing\nallow_cannot_brake: true\ncannot_brake_declare_within_s: 0\n"), ConfigError);
  CHECK_THROWS_AS(Parse("expect: landing\nallow_cannot_brake: yes please\n"), ConfigError);
}

TEST_CASE("cannot_brake: accepted only when the truth certifies it, in time, handled",
          "[verdict][pass_criteria][cannot_brake]") {
  const PassCriteria c = Parse("expect: landing\nallow_cannot_brake: true\n");
  // Certified, declared 0.4 s after the fault, vertical landing at 3.1 <= 2.5 + 1 m/s: pass, and the
  // outcome is the declared infeasibility (the pad and the landing error are not judged).
  const Verdict ok = Evaluate(c, DeclaredCannotBrake());
  CHECK(ok.pass);
  REQUIRE(ok.declared_infeasibility);
  CHECK(*ok.declared_infeasibility == "cannot_brake");

  // Key absent: any unexpected declaration fails, as before.
  CHECK(FailsWith(Evaluate(Parse("expect: landing\n"), DeclaredCannotBrake()), "declared infeasible (cannot_brake)"));
  // No propulsion fault: no certificate to lean on.
  FlightFacts nf = DeclaredCannotBrake();
  nf.braking_bound.reset();
  CHECK(FailsWith(Evaluate(c, nf), "declared cannot_brake at 30.40 s without a propulsion fault"));
  // The truth says it could brake: the declaration is a false alarm, named with the figures.
  FlightFacts could = DeclaredCannotBrake();
  could.braking_bound->min_touchdown_speed_mps.reset();
  could.braking_bound->height_m = 12.0;
  could.braking_bound->soft_at_height_m = 4.25;
  CHECK(FailsWith(Evaluate(c, could), "declared cannot_brake at 30.40 s, but ideal braking from the fault state "
                                      "(12.00 m, -4.00 m/s) reaches 0.60 m/s at 4.25 m"));
  // A bound within the soft speed (0.5 + 0.1 = 0.6, inclusive) is no certificate either; just above it is.
  FlightFacts edge = DeclaredCannotBrake();
  edge.braking_bound->min_touchdown_speed_mps = 0.6;
  edge.touchdown_vz_mps = 1.0;
  CHECK(FailsWith(Evaluate(c, edge), "touches down at 0.600 m/s <= 0.60 m/s"));
  edge.braking_bound->min_touchdown_speed_mps = 0.61;
  CHECK(Evaluate(c, edge).pass);
  // A capped bound (neither event): no certificate.
  FlightFacts capped = DeclaredCannotBrake();
  capped.braking_bound->min_touchdown_speed_mps.reset();
  capped.braking_bound->capped = true;
  CHECK(FailsWith(Evaluate(c, capped), "gives no certificate"));
}

TEST_CASE("cannot_brake: timing, safe action, touchdown speed margin, tilt and rate each fail on their own",
          "[verdict][pass_criteria][cannot_brake]") {
  const PassCriteria c = Parse("expect: landing\nallow_cannot_brake: true\n");
  auto fails_once = [&](auto mutate, const std::string& text) {
    FlightFacts f = DeclaredCannotBrake();
    mutate(f);
    const Verdict v = Evaluate(c, f);
    return !v.pass && v.failures.size() == 1 && FailsWith(v, text);
  };
  // Declared at the fault (30.0) and at fault + 1.0 s pass (inclusive); before it or later fail.
  FlightFacts at = DeclaredCannotBrake();
  at.declared_at_s = 30.0;
  CHECK(Evaluate(c, at).pass);
  at.declared_at_s = 31.0;
  CHECK(Evaluate(c, at).pass);
  CHECK(fails_once([](FlightFacts& f) { f.declared_at_s = 29.99; }, "before the propulsion fault at 30.00 s"));
  CHECK(fails_once([](FlightFacts& f) { f.declared_at_s = 31.01; }, "more than 1.00 s after the propulsion fault"));
  CHECK(fails_once([](FlightFacts& f) { f.declared_at_s = 30.8; f.touchdown_t_s = 30.8; },
                   "not before the touchdown at 30.80 s"));
  CHECK(fails_once([](FlightFacts& f) { f.safe_action = "flight_termination"; },
                   "safe action flight_termination, expected vertical_landing"));
  CHECK(fails_once([](FlightFacts& f) { f.safe_action.reset(); }, "safe action none"));
  // Speed: 2.5 + 1.0 = 3.5 m/s passes (inclusive), 3.51 fails.
  FlightFacts sp = DeclaredCannotBrake();
  sp.touchdown_vz_mps = 3.5;
  CHECK(Evaluate(c, sp).pass);
  CHECK(fails_once([](FlightFacts& f) { f.touchdown_vz_mps = 3.51; }, "> the ideal-braking bound 2.500 + 1.00 m/s"));
  CHECK(fails_once([](FlightFacts& f) { f.tilt_deg = 5.1; }, "cannot_brake: tilt at touchdown 5.10 deg"));
  CHECK(fails_once([](FlightFacts& f) { f.rate_norm_dps = 10.5; }, "cannot_brake: angular rate norm"));
  CHECK(fails_once([](FlightFacts& f) { f.touched_down = false; }, "cannot_brake: no touchdown"));
  // The margin is a key.
  const PassCriteria tight = Parse("expect: landing\nallow_cannot_brake: true\ncannot_brake_speed_margin_mps: 0.5\n");
  CHECK(FailsWith(Evaluate(tight, DeclaredCannotBrake()), "> the ideal-braking bound 2.500 + 0.50 m/s"));
  const PassCriteria quick = Parse("expect: landing\nallow_cannot_brake: true\ncannot_brake_declare_within_s: 0.3\n");
  CHECK(FailsWith(Evaluate(quick, DeclaredCannotBrake()), "more than 0.30 s after"));
}

TEST_CASE("cannot_brake: not declared although certified fails on the landing and says so",
          "[verdict][pass_criteria][cannot_brake]") {
  const PassCriteria c = Parse("expect: landing\nallow_cannot_brake: true\n");
  FlightFacts f = GoodLanding();
  f.braking_bound = HardBound();
  f.touchdown_vz_mps = 3.1;
  const Verdict v = Evaluate(c, f);
  CHECK_FALSE(v.pass);
  REQUIRE(v.failures.size() == 2);
  CHECK_THAT(v.failures[0], Catch::StartsWith("touchdown vertical speed 3.100 m/s"));
  CHECK(v.failures[1] ==
        "the truth certifies no soft landing existed after the propulsion fault at 30.00 s (ideal braking from "
        "(3.00 m, -4.00 m/s) touches down at 2.500 m/s) and cannot_brake was not declared");
  // Without the key, the landing checks alone (the verdict of every other row does not change).
  const Verdict plain = Evaluate(Parse("expect: landing\n"), f);
  CHECK(plain.failures.size() == 1);
  // A bound that could brake adds nothing; a good landing stays a pass even with a certificate.
  FlightFacts soft = f;
  soft.braking_bound->min_touchdown_speed_mps.reset();
  soft.braking_bound->soft_at_height_m = 1.0;
  CHECK(Evaluate(c, soft).failures.size() == 1);
  FlightFacts good = GoodLanding();
  good.braking_bound = HardBound();
  CHECK(Evaluate(c, good).pass);
}

TEST_CASE("cannot_brake: JoinFacts carries the simulator's certificate", "[verdict][cannot_brake]") {
  const PassCriteria c = Parse("expect: landing\nallow_cannot_brake: true\n");
  fsvf::run::SimFacts sim;
  sim.ever_airborne = true;
  sim.braking_bound = HardBound();
  const FlightFacts f = JoinFacts(c, {}, sim, fsvf::run::FswFacts{});
  REQUIRE(f.braking_bound);
  CHECK(f.braking_bound->min_touchdown_speed_mps == 2.5);
  CHECK_FALSE(JoinFacts(c, {}, fsvf::run::SimFacts{}, fsvf::run::FswFacts{}).braking_bound);
}
