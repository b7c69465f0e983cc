#include "common/config/config_node.hpp"

#include <catch2/catch.hpp>

using namespace fsvf;

namespace {
std::string ErrorOf(const std::string& text, const std::function<void(ConfigNode&)>& read) {
  try {
    ConfigNode n = ConfigNode::LoadString(text, "f.yaml");
    read(n);
    n.Finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("Config reads values, defaults and records the resolved tree", "[common][config]") {
  ConfigNode n = ConfigNode::LoadString("a_kg: 2.5\nsub:\n  v_m: [1, 2, 3]\n", "f.yaml");
  CHECK(n.Number("a_kg", Range::Positive()) == 2.5);
  CHECK(n.Number("b_s", 7.0, Range::Positive()) == 7.0);
  ConfigNode sub = n.Child("sub");
  CHECK(sub.Vector3("v_m") == Vec3(1, 2, 3));
  sub.Finish();
  n.Finish();
  const std::string text = n.ResolvedText();
  CHECK(text.find("b_s: 7") != std::string::npos);
  CHECK(text.find("v_m: [1, 2, 3]") != std::string::npos);
}

TEST_CASE("Config errors name file, line, column, key and reason", "[common][config]") {
  auto num = [](const char* key) { return [key](ConfigNode& n) { (void)n.Number(key, Range::Positive()); }; };
  CHECK(ErrorOf("x: 1\n", num("m_kg")) == "f.yaml:1:1: m_kg: missing required key");
  CHECK(ErrorOf("m_kg: 1\nzz: 2\n", num("m_kg")) == "f.yaml:2:1: zz: unknown key");
  CHECK(ErrorOf("m_kg: 1\nm_kg: 2\n", num("m_kg")) == "f.yaml:2:1: m_kg: duplicate key");
  CHECK(ErrorOf("m_kg: .nan\n", num("m_kg")) == "f.yaml:1:7: m_kg: must be finite, got '.nan'");
  CHECK(ErrorOf("m_kg: -3\n", num("m_kg")) == "f.yaml:1:7: m_kg: value -3 out of range (0, inf]");
  CHECK(ErrorOf("m_kg: abc\n", num("m_kg")) == "f.yaml:1:7: m_kg: expected a number, got 'abc'");
  CHECK(ErrorOf("m_kg: [1]\n", num("m_kg")) == "f.yaml:1:7: m_kg: expected a number");
  CHECK(ErrorOf("m_kg: 1\n  bad: : :\n", num("m_kg")).rfind("f.yaml:", 0) == 0);
  CHECK(ErrorOf("a:\n  b:\n    c_m: 1\n    c_m: 2\n", [](ConfigNode&) {}) == "f.yaml:4:5: c_m: duplicate key");
  CHECK(ErrorOf("s:\n  v: [1, 2]\n", [](ConfigNode& n) { (void)n.Child("s").Vector3("v"); }) ==
        "f.yaml:2:6: s.v: expected 3 numbers [Up, East, North] or [x, y, z], got 2");
  CHECK(ErrorOf("k: maybe\n", [](ConfigNode& n) { (void)n.Choice("k", {"yes", "no"}); }) ==
        "f.yaml:1:4: k: 'maybe' is not one of: yes, no");
  CHECK(ErrorOf("n: 1.5\n", [](ConfigNode& n) { (void)n.Integer("n"); }) == "f.yaml:1:4: n: expected an integer");
}

TEST_CASE("Assigning a ConfigNode rebinds it and leaves the source tree intact", "[common][config]") {
  ConfigNode a = ConfigNode::LoadString("x_m: 1\n", "a.yaml");
  ConfigNode b = ConfigNode::LoadString("y_m: 2\n", "b.yaml");
  ConfigNode held;
  held = a;
  CHECK(held.Has("x_m"));
  held = b;  // must not overwrite a's tree with b's
  CHECK(a.Has("x_m"));
  CHECK_FALSE(a.Has("y_m"));
  CHECK(held.Number("y_m") == 2.0);
  CHECK(held.File() == "b.yaml");
}
