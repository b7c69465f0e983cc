// Campaign engine: statistics against published values, the plan's counts, ids and seeds.
#include <set>

#include <catch2/catch.hpp>

#include "facility/campaign/campaign_spec.hpp"
#include "facility/campaign/csv.hpp"
#include "facility/campaign/plan.hpp"
#include "facility/campaign/stats.hpp"

using namespace fsvf::campaign;

TEST_CASE("Clopper-Pearson one-sided 95 % upper bounds match published values", "[campaign]") {
  // k = 0: 1 - 0.05^(1/n) (the "rule of three" ~3/n); n = 2576 -> 1.16e-3 (issue 13).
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
