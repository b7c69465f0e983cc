// Resolved trees: shortest round-trip numbers, every value used (defaults, ignored subtrees), and a
// resolved file that loads back to exactly what the original file gave.
#include "common/config/resolved_config.hpp"

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

using namespace fsvf;

namespace {

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

double Reparse(const std::string& text) {
  ConfigNode n = ConfigNode::LoadString("x: " + text + "\n", "r.yaml");
  return n.Number("x");
}

// Everything a parser of this test file reads, in reading order.
struct Values {
  std::vector<double> numbers;
  std::vector<std::string> strings;
  std::vector<int> integers;
  std::vector<bool> flags;
};

Values ReadAll(ConfigNode& root) {
  Values v;
  v.strings.push_back(root.String("name"));
  v.strings.push_back(root.String("description", ""));
  v.strings.push_back(root.String("note"));
  v.strings.push_back(root.String("empty"));
  v.strings.push_back(root.String("looks_null"));
  v.numbers.push_back(root.Number("duration_s", Range::Positive()));
  v.numbers.push_back(root.Number("gain", 0.1, Range::Any()));
  v.numbers.push_back(root.Number("tiny", 1e-300, Range::Any()));
  v.numbers.push_back(root.Number("angle_deg", 0.3 * 57.29577951308232, Range::Any()));
  v.integers.push_back(root.Integer("count", 5000, Range::Any()));
  v.integers.push_back(root.Integer("seed", 1, Range::NonNegative()));
  v.flags.push_back(root.Bool("flag", true));
  ConfigNode env = root.Child("environment");
  for (double x : env.Vector3("wind_I_mps", Vec3(0.1, 0.2, 0.3))) v.numbers.push_back(x);
  for (double x : env.Vector3("gust_I_mps")) v.numbers.push_back(x);
  for (double x : env.Numbers("table")) v.numbers.push_back(x);
  env.Finish();
  for (const std::string& s : root.Strings("tags")) v.strings.push_back(s);
  for (ConfigNode& f : root.List("faults")) {
    v.strings.push_back(f.Choice("type", {"thrust_range", "vane_range"}));
    v.numbers.push_back(f.Number("t_s", Range::NonNegative()));
    v.numbers.push_back(f.Number("efficiency", 1.0, Range::Positive()));
    f.Finish();
  }
  root.Ignore("flight_sw");  // another parser's subtree
  root.Finish();
  return v;
}

const char* const kFile =
    "name: resolved test\n"
    "note: |\n"
    "  two lines,\n"
    "  with: a colon # and a hash\n"
    "empty: ''\n"
    "looks_null: 'null'\n"
    "duration_s: 1e1\n"
    "tiny: 5e-324\n"
    "seed: 3\n"
    "environment:\n"
    "  gust_I_mps: [0.1, -0.0, 123456789.123]\n"
    "  table: [1, 2.50, 1e-5, 0.3]\n"
    "tags: [a, 'true', '1.0']\n"
    "faults:\n"
    "  - {type: vane_range, t_s: 33.3}\n"
    "  - type: thrust_range\n"
    "    t_s: 0.1\n"
    "    efficiency: 0.7\n"
    "flight_sw:\n"
    "  guidance: {v_max_mps: 6, lambda1: 1e-3}\n";

void RequireSame(const Values& a, const Values& b) {
  REQUIRE(a.numbers.size() == b.numbers.size());
  for (std::size_t i = 0; i < a.numbers.size(); ++i) {
    INFO("number " << i << ": " << a.numbers[i] << " vs " << b.numbers[i]);
    CHECK(Bits(a.numbers[i]) == Bits(b.numbers[i]));
  }
  CHECK(a.strings == b.strings);
  CHECK(a.integers == b.integers);
  CHECK(a.flags == b.flags);
}

std::string Emit(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

}  // namespace

TEST_CASE("FormatShortest prints the shortest decimal that parses back bit for bit", "[common][config]") {
  const std::vector<std::pair<double, std::string>> cases = {
      {0.1, "0.1"}, {1e-300, "1e-300"}, {123456789.123, "123456789.123"}, {-0.0, "-0"},
      {5e-324, "5e-324"}, {3.0, "3"}, {-42.0, "-42"}, {1e6, "1000000"}, {2.5e-5, "2.5e-05"},
      {1.7976931348623157e308, "1.7976931348623157e+308"}, {0.30000000000000004, "0.30000000000000004"},
      {9007199254740993.0, "9007199254740992"}};
  for (const auto& [x, text] : cases) {
    INFO(text);
    CHECK(FormatShortest(x) == text);
    CHECK(Bits(Reparse(FormatShortest(x))) == Bits(x));
  }
  // Integers stay integers in the resolved tree (Integer() and integral Number() values).
  ConfigNode n = ConfigNode::LoadString("a: 5000\nb: 1e6\nc: 0.1\n", "i.yaml");
  (void)n.Integer("a");
  (void)n.Number("b");
  (void)n.Number("c");
  CHECK(n.ResolvedText() == "a: 5000\nb: 1000000\nc: 0.1\n");
}

TEST_CASE("A resolved file re-loads to exactly the values of the original parse", "[common][config]") {
  ConfigNode first = ConfigNode::LoadString(kFile, "m.yaml");
  const Values a = ReadAll(first);
  // Ignored subtrees are not recorded by the reads, but the resolved file carries them as written.
  CHECK(Emit(first.Resolved()).find("flight_sw") == std::string::npos);
  const std::string resolved = Emit(first.ResolvedFile());
  INFO(resolved);
  CHECK(resolved.find("gain: 0.1\n") != std::string::npos);  // default, shortest form
  CHECK(resolved.find("tiny: 5e-324\n") != std::string::npos);
  CHECK(resolved.find("gust_I_mps: [0.1, -0, 123456789.123]") != std::string::npos);
  CHECK(resolved.find("lambda1: 1e-3") != std::string::npos);  // ignored: as written

  ConfigNode second = ConfigNode::LoadString(resolved, "resolved.yaml");
  const Values b = ReadAll(second);
  RequireSame(a, b);
  // A fixed point: resolving the resolved file gives the same text.
  CHECK(Emit(second.ResolvedFile()) == resolved);
  ConfigNode fsw = ConfigNode::LoadString(resolved, "resolved.yaml").Child("flight_sw").Child("guidance");
  CHECK(fsw.Number("lambda1") == 1e-3);
}

TEST_CASE("A resolved file carries the overridden values", "[common][config]") {
  const std::vector<ConfigOverride> o = {ParseOverride("faults.1.t_s=34"), ParseOverride("environment.table=[9]"),
                                         ParseOverride("flight_sw.guidance.v_max_mps=5"), SeedOverride("7")};
  ConfigNode first = ConfigNode::LoadString(kFile, "m.yaml", o);
  const Values a = ReadAll(first);
  ConfigNode second = ConfigNode::LoadString(Emit(first.ResolvedFile()), "resolved.yaml");
  const Values b = ReadAll(second);
  RequireSame(a, b);
  CHECK(b.integers[1] == 7);
  CHECK(second.Overrides().empty());
  CHECK(ConfigNode::LoadString(Emit(first.ResolvedFile()), "r.yaml").Child("flight_sw").Child("guidance").Number(
            "v_max_mps") == 5.0);
}

TEST_CASE("WriteResolvedMission writes a mission and its vehicle, provenance in comments", "[common][config]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "fsvf_resolved_config_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string vehicle_text = "name: v\nmass_kg: 61.6\ninertia: [0.1, 0.2, 0.3]\n";
  ConfigNode vehicle = ConfigNode::LoadString(vehicle_text, "vehicles/v.yaml");
  (void)vehicle.String("name");
  (void)vehicle.Number("mass_kg");
  (void)vehicle.Vector3("inertia");
  (void)vehicle.String("description", "");
  vehicle.Finish();
  ConfigNode mission = ConfigNode::LoadString(std::string(kFile) + "vehicle: ../vehicles/v.yaml\n", "missions/m.yaml",
                                              {ParseOverride("duration_s=12"), SeedOverride("7")});
  (void)mission.String("vehicle");  // before ReadAll's Finish(), as the mission parser reads it
  (void)ReadAll(mission);
  WriteResolvedMission(dir, mission, vehicle, ResolvedProvenance{{{"mission", 7}, {"sensors", 8}}});

  auto read = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  const std::string m = read(dir / kResolvedMissionFile);
  INFO(m);
  CHECK(m.rfind("# ", 0) == 0);
  CHECK(m.find("# mission_file: missions/m.yaml\n") != std::string::npos);
  CHECK(m.find("# vehicle_file: vehicles/v.yaml\n") != std::string::npos);
  CHECK(m.find("# seeds: mission 7, sensors 8\n") != std::string::npos);
  CHECK(m.find("# overrides: --set duration_s=12 --seed 7\n") != std::string::npos);
  CHECK(m.find("# git_revision: ") != std::string::npos);
  CHECK(m.find("\nvehicle: vehicle.resolved.yaml\n") != std::string::npos);
  CHECK(m.find("\nduration_s: 12\n") != std::string::npos);
  // The comment-free body is what follows the comments.
  CHECK(m.substr(m.find("\nvehicle: ") + 1) == ResolvedMissionYaml(mission));

  ConfigNode again = ConfigNode::LoadFile((dir / kResolvedMissionFile).string());
  CHECK(again.String("vehicle") == kResolvedVehicleFile);
  const Values v = ReadAll(again);
  CHECK(v.numbers[0] == 12.0);
  ConfigNode veh = ConfigNode::LoadFile((dir / kResolvedVehicleFile).string());
  CHECK(veh.String("name") == "v");
  CHECK(Bits(veh.Number("mass_kg")) == Bits(61.6));
  CHECK(veh.Vector3("inertia") == Vec3(0.1, 0.2, 0.3));
  CHECK(veh.String("description").empty());
  veh.Finish();
  fs::remove_all(dir);
}

TEST_CASE("Section records the defaults of an absent section and reads a present one like Child", "[common][config]") {
  ConfigNode n = ConfigNode::LoadString("a:\n  x_s: 2\n", "s.yaml");
  ConfigNode a = n.Section("a");
  CHECK(a.Number("x_s", 1.0, Range::Any()) == 2.0);
  CHECK(a.Number("y_s", 3.0, Range::Any()) == 3.0);
  a.Finish();
  ConfigNode b = n.Section("b");
  CHECK(b.Number("z_m", 0.5, Range::Any()) == 0.5);
  b.Finish();
  n.Finish();
  CHECK(n.ResolvedText() == "a:\n  x_s: 2\n  y_s: 3\nb:\n  z_m: 0.5\n");
  // A required key in an absent section is reported at the parent mapping.
  ConfigNode m = ConfigNode::LoadString("k: 1\n", "s.yaml");
  CHECK_THROWS_WITH(m.Section("c").Number("w"), "s.yaml:1:1: c.w: missing required key");
}
