#include "common/config/config_node.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace fsvf {
namespace {

std::string MarkText(const std::string& file, const YAML::Mark& m) {
  // yaml-cpp marks are 0-based; editors count from 1.
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// yaml-cpp keeps duplicate keys silently; walk the tree once and reject them.
void RejectDuplicates(const YAML::Node& n, const std::string& file) {
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) {
        throw ConfigError(MarkText(file, kv.first.Mark()) + ": " + key + ": duplicate key");
      }
      RejectDuplicates(kv.second, file);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) RejectDuplicates(item, file);
  }
}

std::string FormatNumber(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

}  // namespace

bool Range::Contains(double x) const {
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string Range::Describe() const {
  return std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) +
         (hi_open ? ")" : "]");
}

ConfigNode::ConfigNode(std::shared_ptr<State> state, YAML::Node node, YAML::Node resolved,
                       std::string path)
    : state_(std::move(state)),
      node_(std::move(node)),
      resolved_(std::move(resolved)),
      path_(std::move(path)),
      used_(std::make_shared<std::vector<std::string>>()) {}

ConfigNode::ConfigNode()
    : ConfigNode(std::make_shared<State>(), YAML::Node(), YAML::Node(), "") {}

ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  if (this == &other) return *this;
  state_ = other.state_;
  node_.reset(other.node_);
  resolved_.reset(other.resolved_);
  path_ = other.path_;
  used_ = other.used_;
  return *this;
}

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return LoadString(text.str(), path);
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(MarkText(name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(name + ":1:1: the file must be a mapping of keys to values");
  RejectDuplicates(root, name);
  auto state = std::make_shared<State>();
  state->file = name;
  return ConfigNode(state, root, YAML::Node(YAML::NodeType::Map), "");
}

std::string ConfigNode::Where() const { return MarkText(state_->file, node_.Mark()); }

std::string ConfigNode::Located(const YAML::Node& n) const { return MarkText(state_->file, n.Mark()); }

std::string ConfigNode::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool ConfigNode::Has(const std::string& key) const {
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == key) return true;
  }
  return false;
}

void ConfigNode::Fail(const std::string& key, const std::string& reason) const {
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == key) {
      throw ConfigError(Located(kv.second) + ": " + KeyPath(key) + ": " + reason);
    }
  }
  throw ConfigError(Where() + ": " + KeyPath(key) + ": " + reason);
}

YAML::Node ConfigNode::Get(const std::string& key) const {
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == key) {
      if (kv.second.IsNull()) Fail(key, "has no value");
      return kv.second;
    }
  }
  Fail(key, "missing required key");
}

void ConfigNode::MarkUsed(const std::string& key) { used_->push_back(key); }

double ConfigNode::ToNumber(const YAML::Node& n, const std::string& key, Range range) const {
  if (!n.IsScalar()) Fail(key, "expected a number");
  double x = 0.0;
  const std::string& s = n.Scalar();
  // yaml-cpp reads ".nan"/".inf"; reject them and anything that is not a number.
  if (!YAML::convert<double>::decode(n, x)) Fail(key, "expected a number, got '" + s + "'");
  if (!std::isfinite(x)) Fail(key, "must be finite, got '" + s + "'");
  if (!range.Contains(x)) {
    Fail(key, "value " + FormatNumber(x) + " out of range " + range.Describe());
  }
  return x;
}

double ConfigNode::Number(const std::string& key, Range range) {
  const double x = ToNumber(Get(key), key, range);
  MarkUsed(key);
  resolved_[key] = x;
  return x;
}

double ConfigNode::Number(const std::string& key, double dflt, Range range) {
  if (!Has(key)) {
    MarkUsed(key);
    resolved_[key] = dflt;
    return dflt;
  }
  return Number(key, range);
}

int ConfigNode::Integer(const std::string& key, Range range) {
  const YAML::Node n = Get(key);
  const double x = ToNumber(n, key, range);
  if (x != std::floor(x) || std::fabs(x) > 2.0e9) Fail(key, "expected an integer");
  MarkUsed(key);
  const int i = static_cast<int>(x);
  resolved_[key] = i;
  return i;
}

int ConfigNode::Integer(const std::string& key, int dflt, Range range) {
  if (!Has(key)) {
    MarkUsed(key);
    resolved_[key] = dflt;
    return dflt;
  }
  return Integer(key, range);
}

bool ConfigNode::Bool(const std::string& key) {
  const YAML::Node n = Get(key);
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) Fail(key, "expected true or false");
  MarkUsed(key);
  resolved_[key] = b;
  return b;
}

bool ConfigNode::Bool(const std::string& key, bool dflt) {
  if (!Has(key)) {
    MarkUsed(key);
    resolved_[key] = dflt;
    return dflt;
  }
  return Bool(key);
}

std::string ConfigNode::String(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsScalar()) Fail(key, "expected a string");
  MarkUsed(key);
  resolved_[key] = n.Scalar();
  return n.Scalar();
}

std::string ConfigNode::String(const std::string& key, const std::string& dflt) {
  if (!Has(key)) {
    MarkUsed(key);
    resolved_[key] = dflt;
    return dflt;
  }
  return String(key);
}

std::string ConfigNode::Choice(const std::string& key, const std::vector<std::string>& choices) {
  const std::string s = String(key);
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    Fail(key, "'" + s + "' is not one of: " + list);
  }
  return s;
}

std::string ConfigNode::Choice(const std::string& key, const std::vector<std::string>& choices,
                               const std::string& dflt) {
  if (!Has(key)) {
    MarkUsed(key);
    resolved_[key] = dflt;
    return dflt;
  }
  return Choice(key, choices);
}

std::vector<double> ConfigNode::Numbers(const std::string& key, Range each) {
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "expected a list of numbers");
  std::vector<double> out;
  YAML::Node res(YAML::NodeType::Sequence);
  res.SetStyle(YAML::EmitterStyle::Flow);
  for (const auto& item : n) {
    double x = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, x)) {
      throw ConfigError(Located(item) + ": " + KeyPath(key) + ": expected a number");
    }
    if (!std::isfinite(x)) throw ConfigError(Located(item) + ": " + KeyPath(key) + ": must be finite");
    if (!each.Contains(x)) {
      throw ConfigError(Located(item) + ": " + KeyPath(key) + ": value " + FormatNumber(x) +
                        " out of range " + each.Describe());
    }
    out.push_back(x);
    res.push_back(x);
  }
  MarkUsed(key);
  resolved_[key] = res;
  return out;
}

std::vector<std::string> ConfigNode::Strings(const std::string& key,
                                             const std::vector<std::string>& choices) {
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "expected a list of strings");
  std::vector<std::string> out;
  YAML::Node res(YAML::NodeType::Sequence);
  res.SetStyle(YAML::EmitterStyle::Flow);
  for (const auto& item : n) {
    if (!item.IsScalar()) throw ConfigError(Located(item) + ": " + KeyPath(key) + ": expected a string");
    const std::string& s = item.Scalar();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      throw ConfigError(Located(item) + ": " + KeyPath(key) + ": '" + s + "' is not one of: " + list);
    }
    out.push_back(s);
    res.push_back(s);
  }
  MarkUsed(key);
  resolved_[key] = res;
  return out;
}

Vec3 ConfigNode::Vector3(const std::string& key, Range each) {
  const std::vector<double> v = Numbers(key, each);
  if (v.size() != 3) Fail(key, "expected 3 numbers [Up, East, North] or [x, y, z], got " +
                                   std::to_string(v.size()));
  return Vec3(v[0], v[1], v[2]);
}

Vec3 ConfigNode::Vector3(const std::string& key, const Vec3& dflt, Range each) {
  if (!Has(key)) {
    MarkUsed(key);
    YAML::Node res(YAML::NodeType::Sequence);
    res.SetStyle(YAML::EmitterStyle::Flow);
    for (int i = 0; i < 3; ++i) res.push_back(dflt[i]);
    resolved_[key] = res;
    return dflt;
  }
  return Vector3(key, each);
}

ConfigNode ConfigNode::Child(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsMap()) Fail(key, "expected a mapping of keys to values");
  MarkUsed(key);
  YAML::Node res(YAML::NodeType::Map);
  resolved_[key] = res;
  return ConfigNode(state_, n, res, KeyPath(key));
}

std::optional<ConfigNode> ConfigNode::OptionalChild(const std::string& key) {
  if (!Has(key)) {
    MarkUsed(key);
    return std::nullopt;
  }
  return Child(key);
}

std::vector<ConfigNode> ConfigNode::List(const std::string& key, bool required) {
  std::vector<ConfigNode> out;
  if (!Has(key)) {
    if (required) Fail(key, "missing required key");
    MarkUsed(key);
    return out;
  }
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "expected a list");
  MarkUsed(key);
  YAML::Node res(YAML::NodeType::Sequence);
  // Attach `res` to the resolved tree before adding items: yaml-cpp merges node memory on
  // assignment, and items created after a late attach lived in memory freed with the ConfigNodes.
  resolved_[key] = res;
  std::size_t i = 0;
  for (const auto& item : n) {
    const std::string item_path = KeyPath(key) + "[" + std::to_string(i++) + "]";
    if (!item.IsMap()) throw ConfigError(Located(item) + ": " + item_path + ": expected a mapping");
    YAML::Node item_res(YAML::NodeType::Map);
    res.push_back(item_res);
    out.push_back(ConfigNode(state_, item, item_res, item_path));
  }
  return out;
}

void ConfigNode::Finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(used_->begin(), used_->end(), key) == used_->end()) {
      throw ConfigError(MarkText(state_->file, kv.first.Mark()) + ": " + KeyPath(key) +
                        ": unknown key");
    }
  }
}

std::string ConfigNode::ResolvedText() const {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << resolved_;
  return std::string(out.c_str()) + "\n";
}

}  // namespace fsvf
