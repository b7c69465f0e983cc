#include "common/run/run_record.hpp"

#include <catch2/catch.hpp>

using namespace fsvf;
using namespace fsvf::run;

namespace {

RunRecord FullRecord() {
  RunRecord r;
  r.kind = RunKind::kSvfLockstep;
  r.producer = "svf_verdict";
  r.mission = "m";
  r.expected_outcome = "lands";
  r.provenance = {"abc123", "0.1.0", "config/missions/m.yaml", "config/vehicles/v.yaml", 7,
                  {"--seed 7"}, "00ff"};
  SimFacts s;
  // Values that need all 17 digits: the file must give them back bit for bit.
  s.touchdown = TouchdownFacts{12.345678901234567, {0.0, 0.1, -0.30000000000000004},
                               {-0.5, 1e-300, 5e-324}, -0.49999999999999994, 1.25, 3.5, 60.1};
  s.ever_airborne = true;
  s.max_altitude_m = 100.00000000000001;
  s.initial_mass_kg = 61.6;
  s.final_mass_kg = 60.1;
  r.sim = s;
  FswFacts f;
  f.mode_sequence = {-1, 0, 1, 2, 3, 4, -1};
  f.final_mode = -1;
  f.plans = {{1, 0.01, true, "min_fuel", "first_plan", 9.5, 14},
             {2, 25.0, false, "infeasible", "retarget", 180.0, 200},
             {3, 25.5, true, "min_landing_error", "retarget", 12.0, 20}};
  r.fsw = f;
  FlightFacts ff;
  ff.touched_down = true;
  ff.touchdown_pad = "landing";
  ff.landing_error_m = 0.1;
  ff.touchdown_vz_mps = 0.5;
  ff.tilt_deg = 1.0;
  ff.rate_norm_dps = 2.0;
  ff.fuel_used_kg = 1.5;
  ff.plans_applied = 2;
  ff.plan_reasons = {"first_plan", "retarget"};
  r.facts = ff;
  r.verdict = Verdict{false, {"landing error 1.2 m > 1 m"}, std::nullopt};
  r.criteria = {{"expect", "landing"}};
  r.command_digest = "0123456789abcdef";
  r.commands = 4242;
  r.sim_time_s = 42.42;
  r.wall_time_s = 0.1;
  r.realtime_factor = 424.2;
  r.details["counters"]["link"] = {{"crc_errors", 0}};
  return r;
}

}  // namespace

TEST_CASE("A run record survives summary.json bit for bit", "[run_record]") {
  const RunRecord r = FullRecord();
  const nlohmann::json j = ToJson(r);
  const RunRecord back = RunRecordFromJson(nlohmann::json::parse(j.dump(2)), "summary.json");
  CHECK(ToJson(back) == j);
  REQUIRE(back.sim->touchdown.has_value());
  CHECK(back.sim->touchdown->v_I_mps[2] == 5e-324);
  CHECK(back.sim->touchdown->r_I_m[2] == -0.30000000000000004);
  CHECK(back.fsw->PlansApplied() == 2);
  CHECK(back.fsw->MinErrorUsed());
  CHECK(back.fsw->AppliedReasons() == std::vector<std::string>{"first_plan", "retarget"});
  CHECK(j["fuel_used_kg"] == 1.5);
  CHECK(j["verdict"] == "FAIL");
  CHECK(ExitCode(back) == 1);
}

TEST_CASE("Facts that do not exist are null, never 0", "[run_record]") {
  RunRecord r;
  r.producer = "fes";
  SimFacts s;  // never touched down
  s.initial_mass_kg = 61.6;
  s.final_mass_kg = 60.0;
  r.sim = s;
  FlightFacts f;  // judged, but no touchdown: no landing error, no touchdown speed
  r.facts = f;
  r.verdict = Verdict{false, {"no touchdown"}, std::nullopt};
  const nlohmann::json j = ToJson(r);
  CHECK(j["landing_error_m"].is_null());
  CHECK(j["touchdown_vz_mps"].is_null());
  CHECK(j["tilt_deg"].is_null());
  CHECK(j["touchdown_pad"].is_null());
  CHECK(j["sim"]["touchdown"].is_null());
  CHECK(j["touched_down"] == false);
  CHECK(j["command_digest"].is_null());
  CHECK(j["flight"].is_null());

  // A record nobody judged: every judged fact is null, and so is pass.
  RunRecord half;
  half.producer = "vehicle_sim";
  const nlohmann::json h = ToJson(half);
  CHECK(h["pass"].is_null());
  CHECK(h["touched_down"].is_null());
  CHECK(h["landing_error_m"].is_null());
  CHECK(h["verdict"] == "no verdict");
  CHECK(ExitCode(RunRecordFromJson(h, "x")) == 0);
}

TEST_CASE("An invalid run says why and exits 3 whatever the flight did", "[run_record]") {
  RunRecord r = FullRecord();
  r.verdict->pass = true;
  r.valid = false;
  r.invalid_reason = "link: peer lost";
  const nlohmann::json j = ToJson(r);
  CHECK(j["pass"].is_null());
  CHECK(j["verdict"] == "INVALID: link: peer lost");
  CHECK(ExitCode(r) == 3);
  CHECK(RunRecordFromJson(j, "x").invalid_reason == "link: peer lost");
}

TEST_CASE("A bad summary.json is refused naming the file and the key", "[run_record]") {
  nlohmann::json j = ToJson(FullRecord());
  SECTION("missing key") {
    j["sim"]["touchdown"].erase("tilt_deg");
    CHECK_THROWS_WITH(RunRecordFromJson(j, "run/summary.json"),
                      "run/summary.json: sim.touchdown.tilt_deg: missing");
  }
  SECTION("wrong type") {
    j["flight"]["final_mode"] = "four";
    CHECK_THROWS_WITH(RunRecordFromJson(j, "f.json"), Catch::StartsWith("f.json: flight.final_mode: wrong type"));
  }
  SECTION("unknown run kind") {
    j["run_kind"] = "HIL";
    CHECK_THROWS_WITH(RunRecordFromJson(j, "f.json"), "f.json: run_kind: unknown run kind 'HIL'");
  }
  SECTION("bad plan entry") {
    j["flight"]["plans"][1].erase("reason");
    CHECK_THROWS_WITH(RunRecordFromJson(j, "f.json"), "f.json: flight.plans: plans[1].reason: missing");
  }
}

TEST_CASE("Real-time link health round-trips; absent figures are null, never 0", "[run_record]") {
  RunRecord r = FullRecord();
  CHECK(ToJson(r)["link_health"].is_null());  // lockstep, FES: no link health
  LinkHealth h;
  h.commands_applied = 3023;
  h.commands_late = 4;
  h.commands_stale = 1;
  h.periods_held = 14;
  h.command_age_p50_periods = 0.0;
  h.command_age_p99_periods = 1.0;
  h.command_age_max_periods = 3.0;
  h.command_in_effect_max_age_periods = 4.0;
  h.max_wakeup_lateness_ms = 93.682961000000006;
  h.frame_loss_fraction = 0.0012345678901234567;
  h.frames_superseded = 21;
  r.kind = RunKind::kSvfRealtime;
  r.link_health = h;
  const nlohmann::json j = ToJson(r);
  CHECK(j["link_health"]["command_age_p99_periods"] == 1.0);
  const RunRecord back = RunRecordFromJson(nlohmann::json::parse(j.dump()), "x");
  REQUIRE(back.link_health.has_value());
  CHECK(back.link_health->commands_applied == 3023u);
  CHECK(back.link_health->commands_stale == 1u);
  CHECK(back.link_health->command_in_effect_max_age_periods == 4.0);
  CHECK(back.link_health->max_wakeup_lateness_ms == h.max_wakeup_lateness_ms);
  CHECK(back.link_health->frame_loss_fraction == h.frame_loss_fraction);
  CHECK(back.link_health->frames_superseded == 21u);
  CHECK(ToJson(back) == j);
  // flight_sw's side: it applies no commands, so the command figures are null, not 0.
  LinkHealth f;
  f.max_wakeup_lateness_ms = 0.8;
  r.link_health = f;
  const nlohmann::json jf = ToJson(r);
  CHECK(jf["link_health"]["commands_applied"].is_null());
  CHECK(jf["link_health"]["command_age_p50_periods"].is_null());
  CHECK(jf["link_health"]["frame_loss_fraction"].is_null());
  CHECK_FALSE(RunRecordFromJson(jf, "x").link_health->command_age_p50_periods.has_value());
  // A record written before the key existed reads as no link health.
  nlohmann::json old = jf;
  old.erase("link_health");
  CHECK_FALSE(RunRecordFromJson(old, "x").link_health.has_value());
  // A wrong type is refused naming the key.
  nlohmann::json bad = j;
  bad["link_health"]["frames_superseded"] = "many";
  CHECK_THROWS_WITH(RunRecordFromJson(bad, "s.json"), Catch::Contains("s.json: link_health.frames_superseded"));
}

TEST_CASE("An invalid real-time run keeps its reason naming the stalled process", "[run_record]") {
  RunRecord r = FullRecord();
  r.kind = RunKind::kSvfRealtime;
  r.valid = false;
  r.invalid_reason = "stalled: the simulator loop woke 1995 ms late at step 509 (limit 250 ms)";
  const RunRecord back = RunRecordFromJson(ToJson(r), "x");
  CHECK_FALSE(back.valid);
  CHECK(back.invalid_reason == r.invalid_reason);
  CHECK(VerdictText(back) == "INVALID: " + r.invalid_reason);
  CHECK(ExitCode(back) == 3);
}

TEST_CASE("The kind of an invalid run round-trips by name; valid is null; an unknown name is refused",
          "[run_record]") {
  RunRecord r = FullRecord();
  CHECK(ToJson(r)["invalid_kind"].is_null());
  r.valid = false;
  r.invalid_reason = "commands held: 6.0 % of the periods flown on a command older than 2 periods";
  for (const InvalidKind k : kAllInvalidKinds) {
    r.invalid_kind = k;
    const nlohmann::json j = ToJson(r);
    CHECK(j["invalid_kind"] == std::string(InvalidKindName(k)));
    CHECK(RunRecordFromJson(nlohmann::json::parse(j.dump()), "x").invalid_kind == k);
  }
  CHECK(InvalidKindName(InvalidKind::kCommandsHeld) == "commands_held");
  CHECK(InvalidKindName(InvalidKind::kNoRecord) == "no_record");
  CHECK_FALSE(InvalidKindFromName("flaky").has_value());
  nlohmann::json bad = ToJson(r);
  bad["invalid_kind"] = "flaky";
  CHECK_THROWS_WITH(RunRecordFromJson(bad, "s.json"), "s.json: invalid_kind: unknown kind 'flaky'");
  // A record written before the key existed reads as an invalid run of no known kind.
  nlohmann::json old = ToJson(r);
  old.erase("invalid_kind");
  CHECK_FALSE(RunRecordFromJson(old, "x").invalid_kind.has_value());
}

TEST_CASE("The braking certificate round-trips; no propulsion fault is null, an old record reads as none",
          "[run_record]") {
  RunRecord r = FullRecord();
  BrakingBoundFacts b;
  b.t_fault_s = 31.234567890123456;
  b.fault_kind = "thrust_range";
  b.height_m = 3.4000000000000004;
  b.v_up_mps = -4.1;
  b.mass_kg = 60.1;
  b.thrust_N = 580.25;
  b.thrust_max_N = 612.5;
  b.weight_N = 589.3;
  b.soft_speed_mps = 0.6;
  b.min_touchdown_speed_mps = 2.7182818284590451;
  r.sim->braking_bound = b;
  r.facts->braking_bound = b;
  const nlohmann::json j = ToJson(r);
  CHECK(j["sim"]["braking_bound"]["soft_at_height_m"].is_null());
  CHECK(j["braking_bound"]["min_touchdown_speed_mps"] == 2.7182818284590451);
  const RunRecord back = RunRecordFromJson(nlohmann::json::parse(j.dump(2)), "summary.json");
  CHECK(ToJson(back) == j);
  REQUIRE(back.sim->braking_bound);
  CHECK(back.sim->braking_bound->t_fault_s == 31.234567890123456);
  CHECK(back.sim->braking_bound->fault_kind == "thrust_range");
  CHECK(*back.sim->braking_bound->min_touchdown_speed_mps == 2.7182818284590451);
  CHECK_FALSE(back.sim->braking_bound->soft_at_height_m);
  REQUIRE(back.facts->braking_bound);
  CHECK(back.facts->braking_bound->height_m == 3.4000000000000004);

  // No propulsion fault: null in both places, read back as none.
  const nlohmann::json none = ToJson(FullRecord());
  CHECK(none["sim"]["braking_bound"].is_null());
  CHECK(none["braking_bound"].is_null());
  CHECK_FALSE(RunRecordFromJson(none, "x").sim->braking_bound);
  // Written before the key existed: absent reads as none.
  nlohmann::json old = none;
  old["sim"].erase("braking_bound");
  old.erase("braking_bound");
  const RunRecord o = RunRecordFromJson(old, "x");
  CHECK_FALSE(o.sim->braking_bound);
  CHECK_FALSE(o.facts->braking_bound);
  // A malformed certificate names the key.
  nlohmann::json bad = j;
  bad["sim"]["braking_bound"].erase("height_m");
  CHECK_THROWS_WITH(RunRecordFromJson(bad, "s.json"), "s.json: sim.braking_bound.height_m: missing");
}
