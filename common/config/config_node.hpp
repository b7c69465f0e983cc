#pragma once
// Strict YAML configuration reading (yaml-cpp).
//
// Every value is read through a ConfigNode that knows its file and position, so every error reads
// "file:line:col: key: reason". Unknown keys (never read) are rejected by Finish(), duplicate keys
// anywhere in the file are rejected at load, non-finite and out-of-range numbers are rejected at read.
// Every read (including defaults) is mirrored into a "resolved" tree written to each run folder.
// Command-line overrides (`--set key.path=value`, `--seed N`) are applied to the parsed tree before
// any parser reads it, so they are validated like the file; their errors name the override.
//
//   ConfigNode root = ConfigNode::LoadFile("config/vehicles/dtv_single.yaml");
//   const double m = root.Number("mass_wet_kg", Range::Positive());
//   root.Finish();  // throws if the file has a key nobody read
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/math/types.hpp"

namespace fsvf {

/// Bad input at start-up. what() = "file:line:col: key: reason". Executables exit with code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Limits of the loader, checked on the event stream before any tree is built or walked, so that a
/// hostile or broken file fails fast with its position instead of hanging the tool (an alias bomb of a
/// few hundred bytes expands to 10^12 nodes when walked). Mission files use < 10 levels, a few
/// hundred nodes and a handful of aliases.
struct YamlLimits {
  static constexpr int kMaxDepth = 64;                  ///< nested mappings/sequences
  static constexpr long kMaxAliases = 1000;             ///< `*name` references in one document
  static constexpr long long kMaxNodes = 1'000'000;     ///< nodes with every alias expanded
};

/// Checks `text` against YamlLimits (and YAML syntax); throws ConfigError "name:line:col: reason".
void CheckYamlLimits(const std::string& text, const std::string& name);

/// Closed or open interval a number must lie in.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range Between(double lo, double hi) { return {lo, hi, false, false}; }
  [[nodiscard]] bool Contains(double x) const;
  [[nodiscard]] std::string Describe() const;
};

/// Shortest decimal text that parses back to exactly `x` (std::to_chars); integral values up to
/// 1e15 print without exponent ("1000000", "-0"). Used for every number of a resolved tree.
[[nodiscard]] std::string FormatShortest(double x);

/// One command-line override of a loaded file. `key` is a dotted path; list elements are addressed
/// by a 0-based index segment ("faults.1.t_s"); `value` is YAML text ("34", "[0, 3, 0]", "bdf").
struct ConfigOverride {
  std::string key;
  std::string value;
  std::string origin;  ///< as the user wrote it, named in errors: "--set faults.1.t_s=34"
};

/// Parses "key.path=value" (the text of one --set); throws ConfigError naming `origin` (default:
/// "--set " + text) on a missing '=', an empty key or value, an empty segment or a bracket index.
[[nodiscard]] ConfigOverride ParseOverride(const std::string& text, const std::string& origin = "");
/// `--seed N` is `--set seed=N`, named "--seed N" in errors.
[[nodiscard]] ConfigOverride SeedOverride(const std::string& seed_text);

class ConfigNode {
 public:
  /// An empty mapping with no file (placeholder before a load).
  ConfigNode();
  // yaml-cpp's Node::operator= writes through to the node it refers to; a ConfigNode assignment must
  // rebind instead (Node::reset), or assigning one loaded file over another corrupts both trees.
  ConfigNode(const ConfigNode&) = default;
  ConfigNode(ConfigNode&&) noexcept = default;
  ConfigNode& operator=(const ConfigNode& other);
  ConfigNode& operator=(ConfigNode&& other) noexcept { return *this = static_cast<const ConfigNode&>(other); }
  ~ConfigNode() = default;
  /// Parses a file, then applies `overrides` in order; throws ConfigError on a file that cannot be
  /// read ("is a directory", errno's reason), YAML syntax error, YamlLimits exceeded, duplicate key or an override whose path does not exist (a new key may be added
  /// only to an existing mapping: the parsers validate it, Finish() rejects it if unknown).
  static ConfigNode LoadFile(const std::string& path, const std::vector<ConfigOverride>& overrides = {});
  /// Parses text (tests); `name` stands in for the file name in messages.
  static ConfigNode LoadString(const std::string& text, const std::string& name,
                               const std::vector<ConfigOverride>& overrides = {});

  [[nodiscard]] const std::string& File() const { return state_->file; }
  /// The overrides applied at load (provenance of config.resolved.yaml).
  [[nodiscard]] const std::vector<ConfigOverride>& Overrides() const { return state_->overrides; }
  [[nodiscard]] std::string Where() const;   ///< "file:line:col" of this node
  [[nodiscard]] std::string Path() const { return path_; }  ///< dotted key path, e.g. "engine.tau_s"
  [[nodiscard]] bool Has(const std::string& key) const;

  // Required values.
  [[nodiscard]] double Number(const std::string& key, Range range = Range::Any());
  [[nodiscard]] int Integer(const std::string& key, Range range = Range::Any());
  [[nodiscard]] bool Bool(const std::string& key);
  [[nodiscard]] std::string String(const std::string& key);
  [[nodiscard]] Vec3 Vector3(const std::string& key, Range each = Range::Any());
  [[nodiscard]] std::vector<double> Numbers(const std::string& key, Range each = Range::Any());
  // Values with defaults (the default is recorded in the resolved tree).
  [[nodiscard]] double Number(const std::string& key, double dflt, Range range);
  [[nodiscard]] int Integer(const std::string& key, int dflt, Range range);
  [[nodiscard]] bool Bool(const std::string& key, bool dflt);
  [[nodiscard]] std::string String(const std::string& key, const std::string& dflt);
  [[nodiscard]] Vec3 Vector3(const std::string& key, const Vec3& dflt, Range each = Range::Any());
  /// List of strings, each one of `choices` (empty `choices`: any string).
  [[nodiscard]] std::vector<std::string> Strings(const std::string& key,
                                                 const std::vector<std::string>& choices = {});
  /// One of `choices`; error lists them.
  [[nodiscard]] std::string Choice(const std::string& key, const std::vector<std::string>& choices);
  [[nodiscard]] std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                                   const std::string& dflt);

  /// Mapping child (required / optional).
  [[nodiscard]] ConfigNode Child(const std::string& key);
  [[nodiscard]] std::optional<ConfigNode> OptionalChild(const std::string& key);
  /// Mapping child whose keys all have defaults: the child, or an empty mapping when absent, so
  /// that the defaults read from it are recorded in the resolved tree (OptionalChild records nothing
  /// for an absent section). Errors in an absent section point at this mapping.
  [[nodiscard]] ConfigNode Section(const std::string& key);
  /// Sequence of mappings (empty if absent and not required).
  [[nodiscard]] std::vector<ConfigNode> List(const std::string& key, bool required = false);

  /// Marks a key as read by another parser (e.g. vehicle_sim skips the flight_sw section, which the
  /// flight software validates). Nothing is recorded in the resolved tree; ResolvedFile() copies the
  /// subtree as written if no parser recorded it.
  void Ignore(const std::string& key) { MarkUsed(key); }

  /// Rejects every key of this mapping that was never read.
  void Finish() const;
  /// Throws ConfigError located at `key` of this mapping (or at the mapping itself if absent).
  [[noreturn]] void Fail(const std::string& key, const std::string& reason) const;

  /// The tree of everything read, defaults included (for config.resolved.yaml).
  [[nodiscard]] YAML::Node Resolved() const { return resolved_; }
  [[nodiscard]] std::string ResolvedText() const;
  /// A deep copy of Resolved() completed with the keys no parser recorded (Ignore()d subtrees, e.g.
  /// flight_sw in a process that does not fly it) as they stand after the overrides: a file the
  /// loaders accept and read to the same values.
  [[nodiscard]] YAML::Node ResolvedFile() const;

 private:
  struct State {
    std::string file;
    std::vector<ConfigOverride> overrides;
    // Nodes without a position in the file, with what errors located at them name instead: every
    // node an override put into the tree (keys and values, all depths) -> the override; an absent
    // Section() -> its parent's position.
    std::vector<std::pair<YAML::Node, std::string>> located_nodes;
  };

  ConfigNode(std::shared_ptr<State> state, YAML::Node node, YAML::Node resolved, std::string path);
  [[nodiscard]] YAML::Node Get(const std::string& key) const;  // throws if missing
  [[nodiscard]] std::string Located(const YAML::Node& n) const;  // "file:line:col" or the override
  [[nodiscard]] double ToNumber(const YAML::Node& n, const std::string& key, Range range) const;
  [[nodiscard]] std::string KeyPath(const std::string& key) const;
  void MarkUsed(const std::string& key);

  std::shared_ptr<State> state_;
  YAML::Node node_;
  YAML::Node resolved_;
  std::string path_;
  std::shared_ptr<std::vector<std::string>> used_;
};

}  // namespace fsvf
