#include "common/config/config_node.hpp"

#include <sstream>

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

namespace {
std::string LoadError(const std::string& text) {
  try {
    (void)ConfigNode::LoadString(text, "f.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
// The classic billion-laughs document: level i holds ten aliases of level i-1, so level 11 stands for
// 10^12 nodes (600 bytes of text).
std::string AliasBomb(int levels) {
  std::ostringstream s;
  s << "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= levels; ++i) {
    s << "a" << i << ": &a" << i << " [";
    for (int k = 0; k < 10; ++k) s << (k > 0 ? ", " : "") << "*a" << (i - 1);
    s << "]\n";
  }
  return s.str();
}
}  // namespace

TEST_CASE("An alias bomb is refused at its position before any tree walk", "[common][config]") {
  // Before the limits LoadString walked the expanded tree (RejectDuplicates) and never returned.
  const std::string e = LoadError(AliasBomb(11));
  // Level 5 stands for 10^6 + ... nodes: the cap (10^6) is crossed inside line 6 (a5).
  CHECK(e.rfind("f.yaml:6:", 0) == 0);
  CHECK(e.find("more than 1000000 nodes with aliases expanded") != std::string::npos);
  // Below the cap aliases load and expand as YAML says.
  CHECK(LoadError(AliasBomb(2)).empty());
  CHECK(LoadError(AliasBomb(4)).empty());  // 11111 + ... nodes expanded
}

TEST_CASE("An alias bomb one bracket deeper is counted through the inner list", "[common][config]") {
  // a0: &a0 [[x, ..., x]] and a_i: &a_i [[*a_{i-1} x 10]]: each level is 2 + 10 x the one below
  // (12, 122, 1222, ...): level 5 stands for 1222222 nodes, over the cap, level 4 for 122222.
  const auto nested = [](int levels) {
    std::ostringstream s;
    s << "a0: &a0 [[x, x, x, x, x, x, x, x, x, x]]\n";
    for (int i = 1; i <= levels; ++i) {
      s << "a" << i << ": &a" << i << " [[";
      for (int k = 0; k < 10; ++k) s << (k > 0 ? ", " : "") << "*a" << (i - 1);
      s << "]]\n";
    }
    return s.str();
  };
  const std::string e = LoadError(nested(5));
  CHECK(e.rfind("f.yaml:6:", 0) == 0);
  CHECK(e.find("more than 1000000 nodes with aliases expanded") != std::string::npos);
  CHECK(LoadError(nested(4)).empty());
}

TEST_CASE("Alias count and nesting depth limits name the limit and the line", "[common][config]") {
  std::string many = "a: &a 1\nb: [";
  for (int i = 0; i < 1001; ++i) {
    if (i > 0) many += ", ";
    many += "*a";
  }
  many += "]\n";
  const std::string e = LoadError(many);
  CHECK(e.rfind("f.yaml:2:", 0) == 0);
  CHECK(e.find("more than 1000 aliases (the loader's limit)") != std::string::npos);

  const auto nested = [](int depth) {
    return "name: x\nv: " + std::string(static_cast<std::size_t>(depth), '[') +
           std::string(static_cast<std::size_t>(depth), ']') + "\n";
  };
  // 63 brackets + the top mapping = 64 levels: accepted; one more is refused on line 2.
  CHECK(LoadError(nested(63)).empty());
  const std::string deep = LoadError(nested(64));
  CHECK(deep.rfind("f.yaml:2:", 0) == 0);
  CHECK(deep.find("nesting deeper than 64 levels") != std::string::npos);
  // yaml-cpp's own guard (500 levels) said "YAML syntax error: bad file".
  CHECK(LoadError(nested(3000)).find("nesting deeper than 64 levels") != std::string::npos);
}

TEST_CASE("A file that cannot be read says why (directory, errno)", "[common][config]") {
  const auto error_of = [](const std::string& path) {
    try {
      (void)ConfigNode::LoadFile(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Before: "/tmp:1:1: the file must be a mapping" (a directory read as empty text).
  CHECK(error_of("/tmp") == "/tmp: cannot open file: is a directory");
  CHECK(error_of("/nonexistent_fsvf/m.yaml") == "/nonexistent_fsvf/m.yaml: cannot open file: No such file or directory");
  CHECK(error_of("/etc/hostname/m.yaml") == "/etc/hostname/m.yaml: cannot open file: Not a directory");
}

TEST_CASE("An override value is held to the same limits", "[common][config]") {
  std::string e;
  try {
    (void)ConfigNode::LoadString("name: x\n", "f.yaml",
                                 {ParseOverride("name=" + std::string(80, '[') + std::string(80, ']'), "--set name=...")});
  } catch (const ConfigError& ex) {
    e = ex.what();
  }
  CHECK(e.find("--set name=...") == 0);
  CHECK(e.find("nesting deeper than 64 levels") != std::string::npos);
}
