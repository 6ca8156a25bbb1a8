#pragma once
// Private helpers of ilm_config (not installed, not included by other targets): strict, typed
// access to a YAML map that turns every problem into a ConfigError naming the file and the key.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "ilm/config/config_error.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm::config_detail {

/// Reads and parses `path`. A missing, unreadable or malformed file throws a ConfigError naming the
/// file (and the line and column of a YAML syntax error). An empty file gives a null node.
YAML::Node load_yaml_file(const std::string& path);

/// " (line L, column C)" for a node that came from the parser, empty otherwise (1-based).
std::string location(const YAML::Node& node);

/// A YAML map of one file, at the dotted key path `path` ("" for the top level of the file).
/// A null node (empty file, `key:` with no value) reads as an empty map.
class YamlMap {
 public:
  /// Throws unless `node` is a map or null.
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  /// The dotted path of `key` inside this map, as used in error messages.
  std::string key_path(const std::string& key) const;

  /// Throws for the first key that is not in `known`, that is not a plain scalar, or that repeats.
  void reject_unknown_keys(const std::vector<std::string>& known) const;

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  /// The value of `key`; call has() first.
  YAML::Node value(const std::string& key) const { return node_[key]; }

  /// Throws ConfigError(file, key_path(key), reason + where `key`'s value is).
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

  /// Typed reads of a present key. Each throws, naming the key, when the value has another type.
  double number(const std::string& key) const;      ///< a finite, unquoted number
  long long integer(const std::string& key) const;  ///< a base-10 integer
  bool boolean(const std::string& key) const;       ///< true/false (also yes/no, on/off)
  std::string text(const std::string& key) const;   ///< a non-empty scalar
  YamlMap map(const std::string& key) const;        ///< a nested map (or null)
  /// A list of finite, unquoted numbers; `size` > 0 requires exactly that many.
  std::vector<double> numbers(const std::string& key, std::size_t size = 0) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

enum class Bound { AtLeast, Above };

/// Reads `key` into `out` when present; a value below `min` (or not above it) throws naming the key.
void read_number(const YamlMap& map, const std::string& key, double min, Bound bound, double& out);

/// Reads integer `key` into `out` when present; a value outside [min, max] throws naming the key.
template <typename Int>
void read_integer(const YamlMap& map, const std::string& key, long long min, long long max, Int& out) {
  if (!map.has(key)) return;
  const long long value = map.integer(key);
  if (value < min || value > max) {
    map.fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                      std::to_string(value));
  }
  out = static_cast<Int>(value);
}

/// The pose {x, y, theta} at `key` of `map` (a field file's placements, a game script's put-downs):
/// each of the three required and a finite number, no other key.
Pose2 read_pose(const YamlMap& map, const std::string& key);

/// "a map", "a list", "a number '3'": what a node is, for "expected X, got Y" messages.
std::string describe(const YAML::Node& node);

}  // namespace ilm::config_detail
