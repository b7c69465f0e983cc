// Campaign engine: statistics against published values, the plan's counts, ids and seeds.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include <catch2/catch.hpp>

#include "facility/campaign/campaign_spec.hpp"
#include "facility/campaign/diff.hpp"
#include "facility/campaign/csv.hpp"
#include "facility/campaign/merge.hpp"
#include "facility/campaign/plan.hpp"
#include "facility/campaign/result.hpp"
#include "facility/campaign/stats.hpp"

using namespace fsvf::campaign;

TEST_CASE("Clopper-Pearson one-sided 95 % upper bounds match published values", "[campaign]") {
  // k = 0: 1 - 0.05^(1/n) (the "rule of three" ~3/n); n = 2576 -> 1.16e-3 (the full plan).
  CHECK(ClopperPearsonUpper(0, 2576) == Approx(1.1623e-3).epsilon(1e-4));
  CHECK(ClopperPearsonUpper(0, 10) == Approx(0.258866).epsilon(1e-5));
  // The exact bound is the beta quantile qbeta(0.95, k + 1, n - k) (independent reference:
  // scipy.stats.beta.ppf, Debian python3-scipy; k=1,n=10 is the 0.394 of the published tables).
  CHECK(ClopperPearsonUpper(0, 2576) == Approx(0.0011622635950477853).epsilon(1e-7));
  CHECK(ClopperPearsonUpper(1, 10) == Approx(0.39416330243650466).epsilon(1e-7));
  CHECK(ClopperPearsonUpper(5, 100) == Approx(0.1022533776432745).epsilon(1e-7));
  CHECK(ClopperPearsonUpper(2, 50) == Approx(0.12061415542204412).epsilon(1e-7));
  CHECK(ClopperPearsonUpper(10, 10) == 1.0);
  CHECK(ClopperPearsonUpper(0, 0) == 1.0);
}

TEST_CASE("Binomial CDF against hand-computed values", "[campaign]") {
  CHECK(BinomialCdf(0, 3, 0.5) == Approx(0.125));
  CHECK(BinomialCdf(1, 3, 0.5) == Approx(0.5));
  CHECK(BinomialCdf(2, 4, 0.25) == Approx(0.94921875));  // (81 + 108 + 54) / 256
}

TEST_CASE("Describe: median of odd and even counts, mean, extremes", "[campaign]") {
  const Stats a = Describe({3, 1, 2});
  CHECK(a.median == 2);
  CHECK(a.mean == 2);
  CHECK(a.min == 1);
  CHECK(a.max == 3);
  CHECK(Describe({4, 1, 2, 3}).median == 2.5);
  CHECK(Describe({}).count == 0);
}

TEST_CASE("CSV: RFC 4180 quoting round-trips", "[campaign]") {
  const std::vector<std::string> f = {"a", "b,c", "say \"hi\"", "line\nbreak", ""};
  const auto rows = ParseCsv(CsvLine(f) + CsvLine({"x"}), "t.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0] == f);
  CHECK(CsvField("b,c") == "\"b,c\"");
}

TEST_CASE("test_plan: exactly 882 1D, 1036 3D, 658 RTG rows, unique ids, reproducible seeds", "[campaign]") {
  const CampaignSpec spec = LoadCampaign("config/campaigns/test_plan.yaml");
  const std::vector<Scenario> plan = Plan(spec);
  std::map<std::string, int> per;
  std::set<std::string> ids;
  std::set<std::string> groups;
  for (const Scenario& s : plan) {
    ++per[s.cls];
    ids.insert(s.id);
    groups.insert(s.cls + s.variant + s.vehicle);
    CHECK(s.seed == ScenarioSeed(spec.seed, s.index));
  }
  CHECK(per["1D"] == 882);
  CHECK(per["3D"] == 1036);
  CHECK(per["RTG"] == 658);
  CHECK(plan.size() == 2576);
  CHECK(ids.size() == plan.size());
  CHECK(groups.size() == 18);
  // Planning twice gives the same rows (overrides, seeds): a row reruns from the file alone.
  const std::vector<Scenario> again = Plan(LoadCampaign("config/campaigns/test_plan.yaml"));
  REQUIRE(again.size() == plan.size());
  for (std::size_t i = 0; i < plan.size(); i += 97) {
    CHECK(again[i].overrides == plan[i].overrides);
    CHECK(again[i].seed == plan[i].seed);
  }
  // Seeds differ between rows (splitmix64 of the campaign seed and the index).
  std::set<std::uint64_t> seeds;
  for (const Scenario& s : plan) seeds.insert(s.seed);
  CHECK(seeds.size() == plan.size());
}

TEST_CASE("splitmix64 reference values", "[campaign]") {
  // First outputs of the reference splitmix64 generator seeded with 0 (Vigna's splitmix64.c):
  // next() = SplitMix64(state += golden) with our SplitMix64 adding the golden ratio itself.
  CHECK(SplitMix64(0) == 0xE220A8397B1DCDAFULL);
  CHECK(SplitMix64(0x9E3779B97F4A7C15ULL) == 0x6E789E6AA1B965F4ULL);
}

TEST_CASE("stratified sample: every group present, deterministic, about N rows", "[campaign]") {
  const std::vector<Scenario> plan = Plan(LoadCampaign("config/campaigns/test_plan.yaml"));
  const std::vector<Scenario> s = StratifiedSample(plan, 200);
  std::set<std::string> groups;
  for (const Scenario& r : s) groups.insert(r.cls + r.variant + r.vehicle);
  CHECK(groups.size() == 18);
  CHECK(s.size() >= 190);
  CHECK(s.size() <= 210);
  const std::vector<Scenario> tiny = StratifiedSample(plan, 1);
  CHECK(tiny.size() == 18);
  CHECK(StratifiedSample(plan, 200).front().id == s.front().id);
}

TEST_CASE("manifest round-trips every row", "[campaign]") {
  const std::vector<Scenario> plan = Plan(LoadCampaign("config/campaigns/test_plan.yaml"));
  const std::string path = "build-campaign-test-manifest.csv";
  WriteManifest(path, plan);
  const std::vector<Scenario> back = ReadManifest(path);
  std::remove(path.c_str());
  REQUIRE(back.size() == plan.size());
  for (std::size_t i = 0; i < plan.size(); i += 53) {
    CHECK(back[i].id == plan[i].id);
    CHECK(back[i].overrides == plan[i].overrides);
    CHECK(back[i].dispersed == plan[i].dispersed);
    CHECK(RerunCommand(back[i]) == RerunCommand(plan[i]));
  }
}

TEST_CASE("infeasibility column: the run record's declared infeasibility (null when none)", "[campaign]") {
  Scenario s;
  s.id = "3D-fault-single-0015";
  fsvf::facility::FesResult r;
  r.record.valid = true;
  r.record.fsw.emplace();
  CHECK(FlownResult(s, r, 0.1, "fes")["metrics"]["infeasibility"].is_null());
  r.record.fsw->declared_infeasibility = "thrust_below_weight";
  CHECK(FlownResult(s, r, 0.1, "fes")["metrics"]["infeasibility"] == "thrust_below_weight");
}

TEST_CASE("test_plan: declared-infeasibility rows and late retargets the policy accepts", "[campaign]") {
  const std::vector<Scenario> plan = Plan(LoadCampaign("config/campaigns/test_plan.yaml"));
  auto value = [](const Scenario& s, const std::string& key) {
    for (const std::string& o : s.overrides) {
      if (o.rfind(key + "=", 0) == 0) return o.substr(key.size() + 1);
    }
    return std::string();
  };
  auto vec = [](const std::string& text) {  // "[u, e, n]"
    std::vector<double> v;
    std::stringstream ss(text.substr(1));
    std::string item;
    while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
    return v;
  };
  int infeasible = 0, below = 0, above = 0, late = 0, engine_out = 0;
  for (const Scenario& s : plan) {
    if (value(s, "faults").find("engine_out") != std::string::npos) {
      ++engine_out;
      CHECK(s.vehicle == "triple");
    }
    if (s.expected.rfind("declared_infeasible:", 0) == 0) {
      ++infeasible;
      CHECK(s.variant == "fault");
      CHECK(value(s, "pass_criteria.expect") == "declared_infeasible");
      const std::string kind = value(s, "pass_criteria.infeasibility");
      CHECK(s.expected == "declared_infeasible:" + kind);
      // The thrust range really is infeasible at take-off weight (61.6 kg / 126.62 kg, g0).
      const double w_N = (s.vehicle == "single" ? 61.6 : 126.62) * 9.80665;
      const std::string f = value(s, "faults");
      const double tmax = std::stod(f.substr(f.find("thrust_max_N: ") + 14));
      const double tmin = std::stod(f.substr(f.find("thrust_min_N: ") + 14));
      if (kind == "thrust_below_weight") {
        ++below;
        CHECK(tmax < 0.95 * w_N);
      } else {
        ++above;
        CHECK(kind == "min_thrust_above_weight");
        CHECK(tmin > 1.05 * w_N);
      }
    }
    if (s.cls != "RTG") continue;
    CHECK(value(s, "pass_criteria.required_plan_reasons").find("retarget") == std::string::npos);
    const double t_s = std::stod(value(s, "flight_sw.targets.retargets.0.t_s"));
    const std::vector<double> landing = vec(value(s, "pads.1.r_I_m"));
    const std::vector<double> target = vec(value(s, "pads.2.r_I_m"));
    const double d_m = std::hypot(target[1] - landing[1], target[2] - landing[2]);
    const double h_m = vec(value(s, "flight_sw.targets.ascent.r_I_m"))[0];
    // Retarget times on the touchdown's lower bound: far pads before landing guidance, late ones near.
    const double bound_s = std::max(26.0, 19.8 + 0.161 * h_m) + 0.04 * std::hypot(landing[1], landing[2]);
    CHECK(t_s <= bound_s - 3.5 + 1e-3);  // 6 significant digits
    if (d_m > 25.0 + 1e-3) {
      // A far pad: before landing guidance (which begins ~8 s before the touchdown's bound).
      CHECK(t_s <= bound_s - 9.0 + 1e-3);
    } else if (t_s > bound_s - 9.0 + 1e-3) {
      ++late;  // in the last 9 s: near the landing pad (the divert policy's 30 m)
      CHECK(d_m >= 3.0 - 1e-3);
    }
  }
  // Rows 16, 33, ... of each fault group (every: 17): 8 + 10 + 6 per vehicle, kinds alternating.
  CHECK(infeasible == 48);
  CHECK(below == 24);
  CHECK(above == 24);
  CHECK(late > 150);  // phases 0.75-0.97 of the 8-point grid: 276 rows, most in the last 9 s
  CHECK(engine_out > 95);  // a quarter of the triple's 428 fault rows, less the infeasible ones
}

TEST_CASE("dispersion campaigns: every factor value flies the same scenarios", "[campaign]") {
  // One factor at a time: row j of block k and row j of block 0 differ only in the factor's key.
  // (Before: each block drew its own pads and noise, so fuel followed the block, not the factor:
  // 1.27, 0.93, 1.02, 1.03, 0.84 kg alike for drag, cop and mass.)
  for (const char* f : {"config/campaigns/dispersion_drag.yaml", "config/campaigns/dispersion_mass.yaml"}) {
    const CampaignSpec spec = LoadCampaign(f);
    const std::vector<Scenario> plan = Plan(spec);
    REQUIRE(spec.factor);
    const std::size_t per = plan.size() / spec.factor->values.size();
    REQUIRE(per * spec.factor->values.size() == plan.size());
    std::set<std::string> factors;
    for (std::size_t i = per; i < plan.size(); ++i) {
      const Scenario& a = plan[i % per];
      const Scenario& b = plan[i];
      CHECK(a.seed == b.seed);
      REQUIRE(a.overrides.size() == b.overrides.size());
      for (std::size_t k = 0; k < a.overrides.size(); ++k) {
        if (a.overrides[k].rfind(spec.factor->key + "=", 0) == 0) {
          CHECK(a.overrides[k] != b.overrides[k]);
        } else {
          CHECK(a.overrides[k] == b.overrides[k]);
        }
      }
      factors.insert(b.factor);
    }
    CHECK(factors.size() == spec.factor->values.size() - 1);
  }
}

TEST_CASE("plan: a base file over the loader's limits is refused at planning, naming its line", "[campaign]") {
  // The planner reads pads and vehicle numbers from the base itself; it read them with yaml-cpp
  // directly, so a base with an alias bomb was planned (2576 rows, each then failing in its worker).
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("campaign_bomb_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "bases");
  fs::copy_file("config/campaigns/test_plan.yaml", dir / "test_plan.yaml");
  for (const char* b : {"1d.yaml", "3d.yaml", "rtg.yaml"}) {
    fs::copy_file(fs::path("config/campaigns/bases") / b, dir / "bases" / b);
  }
  std::ifstream in("config/campaigns/bases/1d.yaml");
  std::string base((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The vehicle path made absolute so the copy names the same vehicle.
  const std::string rel = "vehicle: ../../vehicles/";
  const auto at = base.find(rel);
  REQUIRE(at != std::string::npos);
  base.replace(at, rel.size(), "vehicle: " + fs::absolute("config/vehicles").string() + "/");
  std::ofstream out(dir / "bases" / "1d.yaml");
  out << base << "\nbomb0: &b0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 11; ++i) {
    out << "bomb" << i << ": &b" << i << " [";
    for (int k = 0; k < 10; ++k) out << (k > 0 ? ", " : "") << "*b" << (i - 1);
    out << "]\n";
  }
  out.close();
  std::string error;
  try {
    const CampaignSpec spec = LoadCampaign((dir / "test_plan.yaml").string());
    (void)Plan(spec);
  } catch (const fsvf::ConfigError& e) {
    error = e.what();
  }
  fs::remove_all(dir);
  CHECK(error.find("1d.yaml:") != std::string::npos);
  CHECK(error.find("more than 1000000 nodes with aliases expanded") != std::string::npos);
}

TEST_CASE("test_plan: every fault-variant landing row allows a certified cannot_brake, no other row", "[campaign]") {
  const std::vector<Scenario> plan = Plan(LoadCampaign("config/campaigns/test_plan.yaml"));
  const std::string key = "pass_criteria.allow_cannot_brake=true";
  int allowed = 0, fault_landing = 0;
  for (const Scenario& s : plan) {
    const bool has = std::find(s.overrides.begin(), s.overrides.end(), key) != s.overrides.end();
    const bool landing = s.expected.rfind("landing:", 0) == 0;
    if (s.variant == "fault" && landing) ++fault_landing;
    CHECK(has == (s.variant == "fault" && landing));
    allowed += has ? 1 : 0;
    if (has) CHECK_THAT(RerunCommand(s), Catch::Contains("--set pass_criteria.allow_cannot_brake=true"));
  }
  CHECK(allowed == fault_landing);
  CHECK(allowed == 2 * (147 + 172 + 109) - 48);  // 808: the fault rows minus the 48 infeasible ones
  // The requirement that judges it.
  const CampaignSpec spec = LoadCampaign("config/campaigns/test_plan.yaml");
  CHECK(std::any_of(spec.requirements.begin(), spec.requirements.end(),
                    [](const Requirement& r) { return r.id == "REQ-MVM-002" && r.criterion == "cannot_brake"; }));
}

TEST_CASE("braking-bound columns: the simulator's certificate (null without a propulsion fault)", "[campaign]") {
  Scenario s;
  s.id = "1D-fault-single-0013";
  fsvf::facility::FesResult r;
  r.record.valid = true;
  r.record.sim.emplace();
  const auto none = FlownResult(s, r, 0.1, "fes")["metrics"];
  for (const char* k : {"fault_t_s", "fault_h_m", "fault_v_up_mps", "fault_twr", "braking_bound_mps", "braking_soft_at_m"}) {
    CHECK(none[k].is_null());
  }
  fsvf::run::BrakingBoundFacts b;
  b.t_fault_s = 30.5;
  b.height_m = 2.5;
  b.v_up_mps = -4.0;
  b.thrust_max_N = 550.0;
  b.weight_N = 500.0;
  b.min_touchdown_speed_mps = 3.25;
  r.record.sim->braking_bound = b;
  const auto m = FlownResult(s, r, 0.1, "fes")["metrics"];
  CHECK(m["fault_t_s"] == 30.5);
  CHECK(m["fault_h_m"] == 2.5);
  CHECK(m["fault_v_up_mps"] == -4.0);
  CHECK(m["fault_twr"] == 1.1);
  CHECK(m["braking_bound_mps"] == 3.25);
  CHECK(m["braking_soft_at_m"].is_null());
}

TEST_CASE("the cannot_brake sentences break requirement criterion cannot_brake", "[campaign]") {
  CHECK(CriteriaOfFailure("declared cannot_brake at 30.40 s without a propulsion fault") ==
        std::vector<std::string>{"cannot_brake"});
  CHECK(CriteriaOfFailure("cannot_brake: tilt at touchdown 5.10 deg > 5.00 deg") == std::vector<std::string>{"cannot_brake"});
  CHECK(CriteriaOfFailure("the truth certifies no soft landing existed after the propulsion fault at 30.00 s (ideal "
                          "braking from (3.00 m, -4.00 m/s) touches down at 2.500 m/s) and cannot_brake was not "
                          "declared") == std::vector<std::string>{"cannot_brake"});
  CHECK(CriteriaOfFailure("touchdown vertical speed 3.100 m/s outside 0.50 +/- 0.10 m/s") ==
        std::vector<std::string>{"touchdown_vz"});
}

TEST_CASE("coverage.cannot_brake: a row with another declaration is not 'certified, not declared'",
          "[campaign]") {
  using nlohmann::json;
  CHECK(CannotBrakeCoverageKey("cannot_brake", 1.4) == "declared_certified");
  CHECK(CannotBrakeCoverageKey("cannot_brake", 0.6) == "declared_not_certified");
  CHECK(CannotBrakeCoverageKey("cannot_brake", json()) == "declared_not_certified");
  CHECK(CannotBrakeCoverageKey(json(), 2.2) == "certified_not_declared");
  // Below the weight the bound is large too, but thrust_below_weight was declared (full plan: 14 rows).
  CHECK(CannotBrakeCoverageKey("thrust_below_weight", 11.7) == "");
  CHECK(CannotBrakeCoverageKey(json(), 0.5) == "");
  CHECK(CannotBrakeCoverageKey(json(), json()) == "");
}

TEST_CASE("campaign diff: timing and rerun paths aside, every changed verdict, digest and fact is named",
          "[campaign][diff]") {
  RunsTable a;
  a.header = {"id", "facility", "seed", "status", "verdict", "reason", "command_digest", "landing_error_m",
              "wall_s", "solve_ms_median", "rerun"};
  a.rows = {{"R1", "fes", "11", "passed", "PASS", "", "d1", "0.01", "0.5", "9.1", "fes --out /home/a/R1"},
            {"R2", "fes", "12", "passed", "PASS", "", "d2", "0.02", "0.4", "8.0", "fes --out /home/a/R2"},
            {"R3", "fes", "13", "failed", "FAIL", "landing error 3.2 m > 1.0 m", "d3", "3.2", "0.4", "8.0", "x"}};
  RunsTable b = a;  // another backend: the same rows, other timing and paths
  for (auto& r : b.rows) {
    r[8] = "0.7";
    r[9] = "12.5";
    r[10] = "fes --out /scratch/b/" + r[0];
  }
  nlohmann::json d = DiffRuns(a, b);
  CHECK(d["identical"] == true);
  CHECK(d["matched"] == 3);
  CHECK(d["changed"].empty());
  // Another revision: R2 now fails, R3 lands; a row only in one folder.
  b.rows[1] = {"R2", "fes", "12", "failed", "FAIL", "touchdown vertical speed 0.71 m/s", "e2", "0.02", "0.4", "8", "x"};
  b.rows[2] = {"R3", "fes", "13", "passed", "PASS", "", "e3", "0.03", "0.4", "8.0", "x"};
  b.rows.push_back({"R4", "fes", "14", "passed", "PASS", "", "d4", "0.01", "0.4", "8.0", "x"});
  d = DiffRuns(a, b);
  CHECK(d["identical"] == false);
  REQUIRE(d["changed"].size() == 2);
  CHECK(d["changed"][0]["id"] == "R2");
  CHECK(d["changed"][0]["changes"]["status"] == nlohmann::json({"passed", "failed"}));
  CHECK(d["changed"][0]["changes"]["command_digest"] == nlohmann::json({"d2", "e2"}));
  CHECK_FALSE(d["changed"][0]["changes"].contains("landing_error_m"));  // unchanged
  CHECK(d["changed"][1]["changes"]["landing_error_m"] == nlohmann::json({"3.2", "0.03"}));
  CHECK(d["status_changes"]["passed->failed"] == 1);
  CHECK(d["status_changes"]["failed->passed"] == 1);
  CHECK(d["only_b"] == nlohmann::json({"R4"}));
  CHECK(d["only_a"].empty());
  // Told as an engineer reads it: what happened first, the digest last, empty values as null.
  CHECK(DescribeChangedRow(d["changed"][0]) ==
        "R2 (fes): status passed -> failed; verdict PASS -> FAIL; reason null -> touchdown vertical speed 0.71 m/s; "
        "command_digest d2 -> e2");
  CHECK(d["largest_fact_changes"]["landing_error_m"] ==
        nlohmann::json({{"id", "R3"}, {"a", 3.2}, {"b", 0.03}, {"delta", 0.03 - 3.2}}));
  // Two campaign seeds: the scenario's columns are counted, not listed; a row whose status changed
  // comes before rows whose facts changed, whatever the ids.
  RunsTable s = a;
  s.header.push_back("d.dispersions.drag_scale");
  for (auto& r : s.rows) r.push_back("1.0");
  RunsTable s2 = s;
  for (auto& r : s2.rows) {
    r[2] = std::to_string(std::stoi(r[2]) + 100);  // seed
    r.back() = "1.1";
  }
  s2.rows[0][7] = "0.015";  // R1 lands elsewhere
  s2.rows[2][3] = "passed";  // R3 passes
  s2.rows[2][4] = "PASS";
  d = DiffRuns(s, s2);
  REQUIRE(d["changed"].size() == 3);
  CHECK(d["changed"][0]["id"] == "R3");
  CHECK(d["changed"][1]["id"] == "R1");
  CHECK(DescribeChangedRow(d["changed"][1]) == "R1 (fes): landing_error_m 0.01 -> 0.015; 2 scenario columns");
  CHECK(d["changed"][2]["id"] == "R2");
  CHECK(DescribeChangedRow(d["changed"][2]) == "R2 (fes): 2 scenario columns");
  CHECK(KindOfColumn("d.wind.gust_mps") == DiffColumnKind::kScenario);
  CHECK(KindOfColumn("touchdown_vz_mps") == DiffColumnKind::kFact);
  CHECK(KindOfColumn("infeasibility") == DiffColumnKind::kOutcome);
  // A table without the columns that identify a row is refused.
  RunsTable bad;
  bad.header = {"id", "status"};
  CHECK_THROWS_WITH(DiffRuns(a, bad), Catch::Contains("no 'facility' column"));
}
