#include "common/config/config_node.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include <sys/stat.h>
#include <yaml-cpp/eventhandler.h>

namespace fsvf {
namespace {

std::string MarkText(const std::string& file, const YAML::Mark& m) {
  // yaml-cpp marks are 0-based; editors count from 1.
  if (m.line < 0) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// Counts depth, aliases and the expanded node count on yaml-cpp's event stream (no tree is built):
// every collection's expanded size is kept per anchor so an alias adds what it stands for.
class LimitCounter : public YAML::EventHandler {
 public:
  // `marks`: false for an override value, whose positions count within the value only (not shown).
  LimitCounter(std::string name, bool marks) : name_(std::move(name)), marks_(marks) {}

  void OnDocumentStart(const YAML::Mark& /*mark*/) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor, 1); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (++aliases_ > YamlLimits::kMaxAliases) {
      Fail(mark, "more than " + std::to_string(YamlLimits::kMaxAliases) + " aliases (the loader's limit)");
    }
    const auto it = anchored_size_.find(anchor);
    Leaf(mark, 0, it == anchored_size_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                const std::string& /*value*/) override {
    Leaf(mark, anchor, 1);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value /*style*/) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Level {
    YAML::anchor_t anchor;
    long long size;
    YAML::Mark mark;
  };
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& why) const {
    throw ConfigError((marks_ ? MarkText(name_, mark) : name_) + ": " + why);
  }
  void Add(const YAML::Mark& mark, long long n) {
    // Saturating: the expanded size of a bomb overflows 64 bits long before it is walked.
    total_ = std::min(total_ + n, YamlLimits::kMaxNodes + 1);
    if (!stack_.empty()) stack_.back().size = std::min(stack_.back().size + n, YamlLimits::kMaxNodes + 1);
    if (total_ > YamlLimits::kMaxNodes) {
      Fail(mark, "more than " + std::to_string(YamlLimits::kMaxNodes) +
                     " nodes with aliases expanded (the loader's limit; an alias bomb?)");
    }
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor, long long n) {
    if (anchor != 0) anchored_size_[anchor] = n;
    Add(mark, n);
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (static_cast<int>(stack_.size()) >= YamlLimits::kMaxDepth) {
      Fail(mark, "nesting deeper than " + std::to_string(YamlLimits::kMaxDepth) + " levels (the loader's limit)");
    }
    Add(mark, 1);
    stack_.push_back({anchor, 1, mark});
  }
  void Close() {
    const Level done = stack_.back();
    stack_.pop_back();
    if (done.anchor != 0) anchored_size_[done.anchor] = done.size;
    // The collection's own node was counted at Open; its children were counted as they came.
    if (!stack_.empty()) stack_.back().size = std::min(stack_.back().size + done.size - 1, YamlLimits::kMaxNodes + 1);
  }

  std::string name_;
  bool marks_;
  std::vector<Level> stack_;
  std::map<YAML::anchor_t, long long> anchored_size_;
  long aliases_ = 0;
  long long total_ = 0;
};

// YamlLimits on the event stream; yaml-cpp's syntax errors pass through (the callers word them).
void CountEvents(const std::string& text, const std::string& name, bool marks) {
  std::istringstream in(text);
  LimitCounter counter(name, marks);
  YAML::Parser parser(in);
  while (parser.HandleNextDocument(counter)) {
  }
}

// yaml-cpp keeps duplicate keys silently; walk the tree once and reject them. `origin` names an
// override value, whose marks count within the value only (not shown).
void RejectDuplicates(const YAML::Node& n, const std::string& file, bool origin = false) {
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) {
        throw ConfigError((origin ? file : MarkText(file, kv.first.Mark())) + ": " + key + ": duplicate key");
      }
      RejectDuplicates(kv.second, file, origin);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) RejectDuplicates(item, file, origin);
  }
}

// Messages keep 17 significant digits (existing fixtures quote them); resolved trees use FormatShortest.
std::string FormatNumber(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> segs;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    segs.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return segs;
    start = dot + 1;
  }
}

void CheckOverride(const ConfigOverride& o) {
  const auto fail = [&o](const std::string& why) { throw ConfigError(o.origin + ": " + why); };
  if (o.key.empty()) fail("empty key (expected key.path=value)");
  if (o.key.find_first_of("[]") != std::string::npos) {
    // One syntax only: index segments need no shell quoting (brackets are glob characters).
    std::string dotted;
    for (const char c : o.key) {
      if (c == '[') dotted += '.';
      else if (c != ']') dotted += c;
    }
    fail("list elements are addressed by an index segment, e.g. '" + dotted + "', not '" + o.key + "'");
  }
  if (o.key.find_first_of(" \t") != std::string::npos) fail("the key must not contain spaces");
  for (const std::string& seg : SplitKey(o.key)) {
    if (seg.empty()) fail("empty segment in key '" + o.key + "'");
  }
  if (o.value.empty()) fail("empty value (write '\"\"' for an empty string)");
}

using OverrideNodes = std::vector<std::pair<YAML::Node, std::string>>;

void RegisterOverrideNodes(const YAML::Node& n, const std::string& origin, OverrideNodes& out) {
  out.emplace_back(n, origin);
  if (n.IsMap()) {
    for (const auto& kv : n) {
      RegisterOverrideNodes(kv.first, origin, out);
      RegisterOverrideNodes(kv.second, origin, out);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) RegisterOverrideNodes(item, origin, out);
  }
}

std::optional<YAML::Node> FindKey(const YAML::Node& map, const std::string& key) {
  for (const auto& kv : map) {
    if (kv.first.Scalar() == key) return kv.second;
  }
  return std::nullopt;
}

std::optional<YAML::Node> FindKeyNode(const YAML::Node& map, const std::string& key) {
  for (const auto& kv : map) {
    if (kv.first.Scalar() == key) return kv.first;
  }
  return std::nullopt;
}

// Replaces (or adds, in an existing mapping) the node at `o.key`. yaml-cpp's Node::operator= on a
// handle bound to a tree node rebinds that tree node to the value (what we want for the target);
// walking uses reset() so that no intermediate node is overwritten.
void ApplyOverride(YAML::Node root, const ConfigOverride& o, OverrideNodes& registry) {
  CheckOverride(o);
  const auto fail = [&o](const std::string& why) { throw ConfigError(o.origin + ": " + why); };
  YAML::Node value;
  try {
    CountEvents(o.value, o.origin, false);
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    fail("YAML syntax error in the value: " + e.msg);
  }
  RejectDuplicates(value, o.origin, true);
  RegisterOverrideNodes(value, o.origin, registry);

  const std::vector<std::string> segs = SplitKey(o.key);
  YAML::Node cur = root;
  std::string here;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string& seg = segs[i];
    const bool last = i + 1 == segs.size();
    const std::string parent = here;
    here = here.empty() ? seg : here + "." + seg;
    if (cur.IsMap()) {
      std::optional<YAML::Node> child = FindKey(cur, seg);
      if (last) {
        if (child) {
          *child = value;
        } else {
          cur[seg] = value;
          if (auto key_node = FindKeyNode(cur, seg)) registry.emplace_back(*key_node, o.origin);
        }
        return;
      }
      if (!child) fail(here + ": no such key (--set adds a key only to an existing mapping)");
      cur.reset(*child);
    } else if (cur.IsSequence()) {
      std::size_t index = 0;
      const char* end = seg.data() + seg.size();
      const auto r = std::from_chars(seg.data(), end, index);
      if (r.ec != std::errc() || r.ptr != end) {
        fail(parent + " is a list: expected an element index, got '" + seg + "'");
      }
      if (index >= cur.size()) {
        fail(here + ": index out of range (" + parent + " has " + std::to_string(cur.size()) +
             " elements, indices from 0)");
      }
      YAML::Node child = cur[index];
      if (last) {
        child = value;
        return;
      }
      cur.reset(child);
    } else {
      fail(parent + ": is a single value, not a mapping or a list (cannot set " + here + ")");
    }
  }
}

// Keys of `source` that no parser recorded (Ignore()d) are copied as they stand.
void FillUnrecorded(YAML::Node resolved, const YAML::Node& source) {
  if (source.IsMap() && resolved.IsMap()) {
    for (const auto& kv : source) {
      const std::string key = kv.first.Scalar();
      if (std::optional<YAML::Node> r = FindKey(resolved, key)) {
        FillUnrecorded(*r, kv.second);
      } else {
        resolved[key] = YAML::Clone(kv.second);
      }
    }
  } else if (source.IsSequence() && resolved.IsSequence() && source.size() == resolved.size()) {
    for (std::size_t i = 0; i < source.size(); ++i) FillUnrecorded(resolved[i], source[i]);
  }
}

}  // namespace

std::string FormatShortest(double x) {
  char buf[64];
  // Integral values print as integers (1e6 -> "1000000", not the shorter "1e+06").
  const bool integral = std::isfinite(x) && x == std::trunc(x) && std::fabs(x) < 1e15;
  const std::to_chars_result r = integral
                                     ? std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed)
                                     : std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

ConfigOverride ParseOverride(const std::string& text, const std::string& origin) {
  ConfigOverride o;
  o.origin = origin.empty() ? "--set " + text : origin;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw ConfigError(o.origin + ": expected key.path=value");
  o.key = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  CheckOverride(o);
  return o;
}

ConfigOverride SeedOverride(const std::string& seed_text) {
  ConfigOverride o{"seed", seed_text, "--seed " + seed_text};
  CheckOverride(o);
  return o;
}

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
      node_(node),  // YAML::Node is a handle without a move constructor: std::move would copy too
      resolved_(resolved),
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

void CheckYamlLimits(const std::string& text, const std::string& name) {
  try {
    CountEvents(text, name, true);
  } catch (const YAML::Exception& e) {
    throw ConfigError(MarkText(name, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

ConfigNode ConfigNode::LoadFile(const std::string& path, const std::vector<ConfigOverride>& overrides) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(path + ": cannot open file: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ConfigError(path + ": cannot open file: is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw ConfigError(path + ": cannot open file: " + std::strerror(errno));
  std::string text;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw ConfigError(path + ": cannot read file: " + std::strerror(err));
  return LoadString(text, path, overrides);
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& name,
                                  const std::vector<ConfigOverride>& overrides) {
  CheckYamlLimits(text, name);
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
  state->overrides = overrides;
  for (const ConfigOverride& o : overrides) ApplyOverride(root, o, state->located_nodes);
  return ConfigNode(state, root, YAML::Node(YAML::NodeType::Map), "");
}

std::string ConfigNode::Where() const { return Located(node_); }

std::string ConfigNode::Located(const YAML::Node& n) const {
  for (const auto& [node, origin] : state_->located_nodes) {
    if (n.is(node)) return origin;
  }
  return MarkText(state_->file, n.Mark());
}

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
  resolved_[key] = FormatShortest(x);
  return x;
}

double ConfigNode::Number(const std::string& key, double dflt, Range range) {
  if (!Has(key)) {
    MarkUsed(key);
    resolved_[key] = FormatShortest(dflt);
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
  std::string s = String(key);  // not const: returned by move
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
    res.push_back(FormatShortest(x));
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
    for (int i = 0; i < 3; ++i) res.push_back(FormatShortest(dflt[i]));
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

ConfigNode ConfigNode::Section(const std::string& key) {
  if (Has(key)) return Child(key);
  MarkUsed(key);
  YAML::Node res(YAML::NodeType::Map);
  resolved_[key] = res;
  const YAML::Node empty(YAML::NodeType::Map);
  state_->located_nodes.emplace_back(empty, Where());
  return ConfigNode(state_, empty, res, KeyPath(key));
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
      throw ConfigError(Located(kv.first) + ": " + KeyPath(key) + ": unknown key");
    }
  }
}

std::string ConfigNode::ResolvedText() const {
  YAML::Emitter out;
  out << resolved_;
  return std::string(out.c_str()) + "\n";
}

YAML::Node ConfigNode::ResolvedFile() const {
  YAML::Node out = YAML::Clone(resolved_);
  FillUnrecorded(out, node_);
  return out;
}

}  // namespace fsvf
