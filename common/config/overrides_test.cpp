// --set / --seed overrides: applied to the tree before any read, validated like the file, and every
// error caused by an override names it.
#include <iostream>
#include <optional>
#include <sstream>
#include <utility>

#include <catch2/catch.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/config_overrides.hpp"
#include "common/cli/validators.hpp"
#include "common/config/config_node.hpp"

using namespace fsvf;

namespace {

const char* const kMission =
    "seedless: 1\n"
    "a_kg: 1.5\n"
    "sub:\n"
    "  v_m: [1, 2, 3]\n"
    "  k: x\n"
    "faults:\n"
    "  - t_s: 33\n"
    "  - t_s: 40\n";

std::vector<ConfigOverride> Sets(std::initializer_list<const char*> texts) {
  std::vector<ConfigOverride> out;
  for (const char* t : texts) out.push_back(ParseOverride(t));
  return out;
}

ConfigNode Load(const std::vector<ConfigOverride>& o) { return ConfigNode::LoadString(kMission, "m.yaml", o); }

// Reads every key of kMission (sub.extra_s optional) and returns the first ConfigError, or "".
std::string ErrorOf(const std::vector<ConfigOverride>& o) {
  try {
    ConfigNode n = Load(o);
    (void)n.Number("seedless");
    (void)n.Number("a_kg", Range::Positive());
    ConfigNode sub = n.Child("sub");
    (void)sub.Vector3("v_m");
    (void)sub.String("k");
    (void)sub.Number("extra_s", 0.0, Range::NonNegative());
    sub.Finish();
    for (ConfigNode& f : n.List("faults")) {
      (void)f.Number("t_s", Range::NonNegative());
      f.Finish();
    }
    (void)n.Integer("seed", 1, Range::Between(0, 2.0e9));
    n.Finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string MalformedError(const char* text) {
  try {
    (void)ParseOverride(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Overrides replace a number, a vector and a list element before the parsers read", "[common][config]") {
  ConfigNode n = Load(Sets({"a_kg=2.5", "sub.v_m=[0, 3, 0]", "faults.1.t_s=34"}));
  CHECK(n.Number("a_kg", Range::Positive()) == 2.5);
  ConfigNode sub = n.Child("sub");
  CHECK(sub.Vector3("v_m") == Vec3(0, 3, 0));
  const std::vector<ConfigNode> faults = n.List("faults");
  REQUIRE(faults.size() == 2);
  CHECK(ConfigNode(faults[0]).Number("t_s") == 33.0);
  CHECK(ConfigNode(faults[1]).Number("t_s") == 34.0);
  // The resolved tree holds the overridden values; Overrides() keeps them for the provenance.
  const std::string text = n.ResolvedText();
  CHECK(text.find("a_kg: 2.5") != std::string::npos);
  CHECK(text.find("v_m: [0, 3, 0]") != std::string::npos);
  CHECK(text.find("t_s: 34") != std::string::npos);
  REQUIRE(n.Overrides().size() == 3);
  CHECK(n.Overrides()[2].origin == "--set faults.1.t_s=34");
}

TEST_CASE("A later override wins; a value may be any YAML (a string, a mapping)", "[common][config]") {
  ConfigNode n = Load(Sets({"a_kg=2", "a_kg=3", "sub={v_m: [4, 5, 6], k: y}"}));
  CHECK(n.Number("a_kg") == 3.0);
  ConfigNode sub = n.Child("sub");
  CHECK(sub.Vector3("v_m") == Vec3(4, 5, 6));
  CHECK(sub.String("k") == "y");
  sub.Finish();
}

TEST_CASE("An override may add a key to an existing mapping: validated, unknown keys rejected", "[common][config]") {
  CHECK(ErrorOf(Sets({"sub.extra_s=2"})).empty());
  ConfigNode n = Load(Sets({"sub.extra_s=2"}));
  CHECK(n.Child("sub").Number("extra_s", 0.0, Range::NonNegative()) == 2.0);
  CHECK(ErrorOf(Sets({"sub.extra_s=-2"})) == "--set sub.extra_s=-2: sub.extra_s: value -2 out of range [0, inf]");
  CHECK(ErrorOf(Sets({"sub.typo_s=2"})) == "--set sub.typo_s=2: sub.typo_s: unknown key");
  CHECK(ErrorOf(Sets({"typo=2"})) == "--set typo=2: typo: unknown key");
  CHECK(ErrorOf(Sets({"sub={v_m: [1, 2, 3], k: x, zz: 1}"})) ==
        "--set sub={v_m: [1, 2, 3], k: x, zz: 1}: sub.zz: unknown key");
  // --seed N is --set seed=N, named as the user wrote it.
  CHECK(ErrorOf({SeedOverride("7")}).empty());
  CHECK(Load({SeedOverride("7")}).Integer("seed", 1, Range::Any()) == 7);
  CHECK(ErrorOf({SeedOverride("3000000000")}) ==
        "--seed 3000000000: seed: value 3000000000 out of range [0, 2000000000]");
}

TEST_CASE("Errors from an overridden value name the override, file values keep file:line:col", "[common][config]") {
  CHECK(ErrorOf(Sets({"a_kg=-1"})) == "--set a_kg=-1: a_kg: value -1 out of range (0, inf]");
  CHECK(ErrorOf(Sets({"a_kg=abc"})) == "--set a_kg=abc: a_kg: expected a number, got 'abc'");
  CHECK(ErrorOf(Sets({"sub.v_m=[1, x, 3]"})) == "--set sub.v_m=[1, x, 3]: sub.v_m: expected a number");
  CHECK(ErrorOf(Sets({"sub.v_m=[1, 2]"})) ==
        "--set sub.v_m=[1, 2]: sub.v_m: expected 3 numbers [Up, East, North] or [x, y, z], got 2");
  CHECK(ErrorOf(Sets({"faults.0.t_s=-5"})) == "--set faults.0.t_s=-5: faults[0].t_s: value -5 out of range [0, inf]");
  CHECK(ErrorOf(Sets({"sub=3"})) == "--set sub=3: sub: expected a mapping of keys to values");
  CHECK(ErrorOf(Sets({"sub={k: x}"})) == "--set sub={k: x}: sub.v_m: missing required key");
  // Another key of the file still reports its position in the file.
  CHECK(ErrorOf(Sets({"a_kg=2", "faults.1.t_s=-1"})) ==
        "--set faults.1.t_s=-1: faults[1].t_s: value -1 out of range [0, inf]");
  ConfigNode n = Load(Sets({"a_kg=2"}));
  CHECK_THROWS_WITH(n.Child("sub").Number("k"), "m.yaml:5:6: sub.k: expected a number, got 'x'");
}

TEST_CASE("Malformed overrides are ConfigErrors naming the override", "[common][config]") {
  CHECK(MalformedError("foo") == "--set foo: expected key.path=value");
  CHECK(MalformedError("=3") == "--set =3: empty key (expected key.path=value)");
  CHECK(MalformedError("a_kg=") == "--set a_kg=: empty value (write '\"\"' for an empty string)");
  CHECK(MalformedError("sub..k=1") == "--set sub..k=1: empty segment in key 'sub..k'");
  CHECK(MalformedError(".a=1") == "--set .a=1: empty segment in key '.a'");
  CHECK(MalformedError("faults[1].t_s=34") ==
        "--set faults[1].t_s=34: list elements are addressed by an index segment, e.g. 'faults.1.t_s', "
        "not 'faults[1].t_s'");
  CHECK(MalformedError("a kg=1") == "--set a kg=1: the key must not contain spaces");
  CHECK(ParseOverride("k=a=b").value == "a=b");  // only the first '=' splits

  // Path errors show at load.
  CHECK(ErrorOf(Sets({"faults.2.t_s=1"})) ==
        "--set faults.2.t_s=1: faults.2: index out of range (faults has 2 elements, indices from 0)");
  CHECK(ErrorOf(Sets({"faults.x.t_s=1"})) == "--set faults.x.t_s=1: faults is a list: expected an element index, got 'x'");
  CHECK(ErrorOf(Sets({"faults.-1.t_s=1"})) ==
        "--set faults.-1.t_s=1: faults is a list: expected an element index, got '-1'");
  CHECK(ErrorOf(Sets({"a_kg.x=1"})) == "--set a_kg.x=1: a_kg: is a single value, not a mapping or a list (cannot set a_kg.x)");
  CHECK(ErrorOf(Sets({"nope.x=1"})) == "--set nope.x=1: nope: no such key (--set adds a key only to an existing mapping)");
  CHECK(ErrorOf(Sets({"a_kg=[1,"})).rfind("--set a_kg=[1,: YAML syntax error in the value: ", 0) == 0);
  CHECK(ErrorOf(Sets({"sub={k: 1, k: 2}"})) == "--set sub={k: 1, k: 2}: k: duplicate key");
}

namespace {
struct CliRun {
  std::optional<int> code;
  std::vector<ConfigOverride> overrides;
  std::string err;
};

CliRun RunCli(std::vector<std::string> args) {
  CLI::App app{"test"};
  OverrideOptions options(app);
  args.insert(args.begin(), "prog");
  std::vector<char*> argv;
  argv.reserve(args.size());
  for (std::string& a : args) argv.push_back(a.data());
  std::ostringstream err;
  std::streambuf* old = std::cerr.rdbuf(err.rdbuf());
  CliRun r;
  r.code = ParseCommandLine(app, static_cast<int>(argv.size()), argv.data());
  std::cerr.rdbuf(old);
  r.err = err.str();
  if (!r.code) r.overrides = options.Overrides();
  return r;
}
}  // namespace

TEST_CASE("OverrideOptions: repeatable --set in order, then --seed; bad values exit 2 naming the option", "[common][config]") {
  const CliRun ok = RunCli({"--set", "a_kg=2", "--seed", "7", "--set", "sub.v_m=[0,3,0]"});
  REQUIRE_FALSE(ok.code);
  REQUIRE(ok.overrides.size() == 3);
  CHECK(ok.overrides[0].key == "a_kg");
  CHECK(ok.overrides[1].key == "sub.v_m");
  CHECK(ok.overrides[1].value == "[0,3,0]");
  CHECK(ok.overrides[2].key == "seed");
  CHECK(ok.overrides[2].origin == "--seed 7");
  CHECK(RunCli({}).overrides.empty());

  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--seed", "-1"}, {"--seed", "abc"}, {"--seed", "1.5"}, {"--seed"}}) {
    const CliRun r = RunCli(bad);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("--seed"));
  }
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--set", "foo"}, {"--set", "faults[1].t_s=3"}, {"--set", "=1"}}) {
    const CliRun r = RunCli(bad);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("--set"));
  }
  CHECK_THAT(RunCli({"--set", "foo"}).err, Catch::Contains("'foo': expected key.path=value"));
  // One value per --set: a second word is not swallowed.
  CHECK(RunCli({"--set", "a=1", "b=2"}).code == 2);
}

namespace {
// Parses `args` with one double option checked by `v`: the exit code (nullopt: accepted) and stderr.
std::pair<std::optional<int>, std::string> ParseWith(const CLI::Validator& v, std::vector<std::string> args) {
  CLI::App app{"t"};
  double x = 0;
  app.add_option("--x-s", x)->check(v);
  std::vector<char*> argv{const_cast<char*>("t")};
  for (std::string& a : args) argv.push_back(a.data());
  std::stringstream err;
  std::streambuf* old = std::cerr.rdbuf(err.rdbuf());
  const auto code = fsvf::ParseCommandLine(app, static_cast<int>(argv.size()), argv.data());
  std::cerr.rdbuf(old);
  return {code, err.str()};
}
}  // namespace

TEST_CASE("cli validators: finite numbers only, the option named; CLI11's own let nan through", "[common][cli]") {
  // The reason for fsvf::cli: CLI11's PositiveNumber and Range accept nan (and inf).
  CHECK_FALSE(ParseWith(CLI::PositiveNumber, {"--x-s", "nan"}).first);
  CHECK_FALSE(ParseWith(CLI::Range(0.0, 5.0), {"--x-s", "nan"}).first);
  for (const char* bad : {"nan", "inf", "-inf", "-1", "0", "1e999", "2s", ""}) {
    const auto [code, err] = ParseWith(fsvf::cli::Positive(), {"--x-s", bad});
    CHECK(code == 2);
    CHECK_THAT(err, Catch::Contains("--x-s"));
  }
  CHECK_THAT(ParseWith(fsvf::cli::Positive(), {"--x-s", "nan"}).second, Catch::Contains("'nan' is not a finite number"));
  CHECK_THAT(ParseWith(fsvf::cli::Positive(), {"--x-s", "-1"}).second, Catch::Contains("'-1' must be > 0"));
  CHECK_FALSE(ParseWith(fsvf::cli::Positive(), {"--x-s", "0.25"}).first);
  CHECK_FALSE(ParseWith(fsvf::cli::NonNegative(), {"--x-s", "0"}).first);
  CHECK(ParseWith(fsvf::cli::NonNegative(), {"--x-s", "-0.1"}).first == 2);
  CHECK_FALSE(ParseWith(fsvf::cli::FiniteRange(0.0, 5.0), {"--x-s", "5"}).first);
  CHECK_THAT(ParseWith(fsvf::cli::FiniteRange(0.0, 5.0), {"--x-s", "5.5"}).second, Catch::Contains("must be <= 5"));
  CHECK_FALSE(ParseWith(fsvf::cli::Finite(), {"--x-s", "-3"}).first);
  CHECK(ParseWith(fsvf::cli::Finite(), {"--x-s", "inf"}).first == 2);
  CHECK(ParseWith(fsvf::cli::IntRange(1, 10), {"--x-s", "1.5"}).first == 2);
  CHECK(ParseWith(fsvf::cli::IntRange(1, 10), {"--x-s", "11"}).first == 2);
  CHECK_FALSE(ParseWith(fsvf::cli::IntRange(1, 10), {"--x-s", "10"}).first);
  // An output path that cannot be created: named with errno's reason.
  CHECK_THAT(ParseWith(fsvf::cli::WritableFile(), {"--x-s", "/proc/fsvf_x/y.json"}).second,
             Catch::Contains("No such file or directory"));
}
