#pragma once
// Strict YAML configuration reading (yaml-cpp).
//
// Every value is read through a ConfigNode that knows its file and position, so every error reads
// "file:line:col: key: reason". Unknown keys (never read) are rejected by Finish(), duplicate keys
// anywhere in the file are rejected at load, non-finite and out-of-range numbers are rejected at read.
// Every read (including defaults) is mirrored into a "resolved" tree written to each run folder.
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
  /// Parses a file; throws ConfigError on a missing file, YAML syntax error or duplicate key.
  static ConfigNode LoadFile(const std::string& path);
  /// Parses text (tests); `name` stands in for the file name in messages.
  static ConfigNode LoadString(const std::string& text, const std::string& name);

  [[nodiscard]] const std::string& File() const { return state_->file; }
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
  /// Sequence of mappings (empty if absent and not required).
  [[nodiscard]] std::vector<ConfigNode> List(const std::string& key, bool required = false);

  /// Marks a key as read by another parser (e.g. vehicle_sim skips the flight_sw section, which the
  /// flight software validates). Nothing is recorded in the resolved tree.
  void Ignore(const std::string& key) { MarkUsed(key); }

  /// Rejects every key of this mapping that was never read.
  void Finish() const;
  /// Throws ConfigError located at `key` of this mapping (or at the mapping itself if absent).
  [[noreturn]] void Fail(const std::string& key, const std::string& reason) const;

  /// The tree of everything read, defaults included (for config.resolved.yaml).
  [[nodiscard]] YAML::Node Resolved() const { return resolved_; }
  [[nodiscard]] std::string ResolvedText() const;

 private:
  struct State {
    std::string file;
  };
  ConfigNode(std::shared_ptr<State> state, YAML::Node node, YAML::Node resolved, std::string path);
  [[nodiscard]] YAML::Node Get(const std::string& key) const;  // throws if missing
  [[nodiscard]] std::string Located(const YAML::Node& n) const;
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
