#include "yaml_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

namespace ilm::config_detail {
namespace {

std::string mark_text(const YAML::Mark& mark) {
  if (mark.is_null()) return "";
  return " (line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1) + ")";
}

/// Quoted scalars ("14", '0.5') carry the non-specific tag "!"; plain ones carry "?".
bool is_quoted(const YAML::Node& node) {
  return node.IsScalar() && node.Tag() == "!";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// "; did you mean 'x'?" for the closest known key within a few typos, else empty.
std::string suggestion(const std::string& key, const std::vector<std::string>& known) {
  const std::string* best = nullptr;
  std::size_t best_distance = 3;
  for (const std::string& candidate : known) {
    const std::size_t distance = edit_distance(key, candidate);
    if (distance < best_distance) {
      best = &candidate;
      best_distance = distance;
    }
  }
  return best != nullptr ? "; did you mean '" + *best + "'?" : "";
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

YAML::Node load_yaml_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw ConfigError(path, "", "file not found");
  if (ec) throw ConfigError(path, "", "cannot access file: " + ec.message());
  if (!fs::is_regular_file(status)) throw ConfigError(path, "", "not a regular file");
  std::ifstream stream(path);
  if (!stream) throw ConfigError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  try {
    return YAML::Load(stream);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", "malformed YAML" + mark_text(e.mark) + ": " + e.msg);
  }
}

std::string location(const YAML::Node& node) {
  return node.IsDefined() ? mark_text(node.Mark()) : "";
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "no value";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return (is_quoted(node) ? "the quoted string '" : "'") + node.Scalar() + "'";
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap() && !node_.IsNull()) {
    const std::string where = path_.empty() ? " at the top level" : "";
    throw ConfigError(file_, path_,
                      "expected a map of keys" + where + ", got " + describe(node_) + location(node_));
  }
}

std::string YamlMap::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::reject_unknown_keys(const std::vector<std::string>& known) const {
  if (!node_.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) {
      throw ConfigError(file_, path_, "keys must be plain names, got " + describe(key) + location(key));
    }
    const std::string& name = key.Scalar();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw ConfigError(
          file_, key_path(name),
          "unknown key" + suggestion(name, known) + " (valid keys: " + join(known) + ")" + location(key));
    }
    if (!seen.insert(name).second) throw ConfigError(file_, key_path(name), "duplicate key" + location(key));
  }
}

void YamlMap::fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(file_, key_path(key), reason + location(value(key)));
}

double YamlMap::number(const std::string& key) const {
  const YAML::Node node = value(key);
  double out = 0.0;
  if (!node.IsScalar() || is_quoted(node) || !YAML::convert<double>::decode(node, out)) {
    fail(key, "expected a number, got " + describe(node));
  }
  if (!std::isfinite(out)) fail(key, "must be finite, got '" + node.Scalar() + "'");
  return out;
}

long long YamlMap::integer(const std::string& key) const {
  const YAML::Node node = value(key);
  if (!node.IsScalar() || is_quoted(node)) fail(key, "expected an integer, got " + describe(node));
  const std::string& text = node.Scalar();
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  long long out = 0;
  const std::from_chars_result result = std::from_chars(first, last, out);
  if (result.ec == std::errc::result_out_of_range) fail(key, "integer '" + text + "' is out of range");
  if (result.ec != std::errc() || result.ptr != last || first == last) {
    fail(key, "expected an integer, got " + describe(node));
  }
  return out;
}

bool YamlMap::boolean(const std::string& key) const {
  const YAML::Node node = value(key);
  bool out = false;
  if (!node.IsScalar() || is_quoted(node) || !YAML::convert<bool>::decode(node, out)) {
    fail(key, "expected true or false, got " + describe(node));
  }
  return out;
}

std::string YamlMap::text(const std::string& key) const {
  const YAML::Node node = value(key);
  if (!node.IsScalar() || node.Scalar().empty()) {
    fail(key, "expected a non-empty string, got " + describe(node));
  }
  return node.Scalar();
}

YamlMap YamlMap::map(const std::string& key) const {
  return YamlMap(value(key), file_, key_path(key));
}

std::vector<double> YamlMap::numbers(const std::string& key, std::size_t size) const {
  const YAML::Node node = value(key);
  if (!node.IsSequence()) fail(key, "expected a list of numbers, got " + describe(node));
  if (size > 0 && node.size() != size)
    fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(node.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    double x = 0.0;
    if (!item.IsScalar() || is_quoted(item) || !YAML::convert<double>::decode(item, x) || !std::isfinite(x))
      fail(key, "item " + std::to_string(i) + ": expected a finite number, got " + describe(item));
    out.push_back(x);
  }
  return out;
}

void read_number(const YamlMap& map, const std::string& key, double min, Bound bound, double& out) {
  if (!map.has(key)) return;
  const double value = map.number(key);
  if (bound == Bound::AtLeast ? value < min : value <= min) {
    std::ostringstream bound_text;
    bound_text << (bound == Bound::AtLeast ? ">= " : "> ") << min;
    map.fail(key, "must be " + bound_text.str() + ", got " + map.value(key).Scalar());
  }
  out = value;
}

Pose2 read_pose(const YamlMap& map, const std::string& key) {
  const YamlMap pose = map.map(key);
  pose.reject_unknown_keys({"x", "y", "theta"});
  for (const char* k : {"x", "y", "theta"})
    if (!pose.has(k)) pose.fail(k, "is missing (a pose is {x, y, theta})");
  return {pose.number("x"), pose.number("y"), pose.number("theta")};
}

}  // namespace ilm::config_detail
