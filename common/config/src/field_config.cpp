#include "ilm/config/field_config.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "yaml_reader.hpp"

namespace ilm {
namespace {

namespace fs = std::filesystem;
using config_detail::YamlMap;

struct DimensionKey {
  const char* name;
  double FieldDimensions::*member;
};

constexpr std::array<DimensionKey, 9> kDimensionKeys = {{
    {"field_length", &FieldDimensions::field_length},
    {"field_width", &FieldDimensions::field_width},
    {"goal_width", &FieldDimensions::goal_width},
    {"goal_area_length", &FieldDimensions::goal_area_length},
    {"goal_area_width", &FieldDimensions::goal_area_width},
    {"penalty_mark_distance", &FieldDimensions::penalty_mark_distance},
    {"centre_circle_diameter", &FieldDimensions::centre_circle_diameter},
    {"penalty_area_length", &FieldDimensions::penalty_area_length},
    {"penalty_area_width", &FieldDimensions::penalty_area_width},
}};

const std::vector<std::string>& file_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out = {"base", "name"};
    for (const DimensionKey& key : kDimensionKeys) out.emplace_back(key.name);
    out.emplace_back("extra_landmarks");
    out.emplace_back("placements");
    return out;
  }();
  return keys;
}

const std::vector<std::string> kLandmarkKeys = {"name", "type", "x", "y"};

/// One file of a base chain, parsed and checked for unknown keys.
struct Layer {
  std::string file;
  YamlMap root;
};

/// The merged result and, per dimension, the file that set it (for messages about base values).
struct Merged {
  FieldConfig config;
  std::array<std::string, kDimensionKeys.size()> source;
};

fs::path canonical_or_absolute(const fs::path& path) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(path, ec);
  return ec ? fs::absolute(path) : out;
}

std::string describe_chain(const std::vector<Layer>& chain, const std::string& last,
                           const std::string& base) {
  std::string out;
  for (const Layer& layer : chain) out += layer.file + " -> ";
  return out + last + " -> " + base;
}

/// The loaded file first, the file without `base` last.
std::vector<Layer> load_chain(const std::string& path) {
  std::vector<Layer> chain;
  std::vector<fs::path> visited;
  std::string file = path;
  for (;;) {
    visited.push_back(canonical_or_absolute(file));
    Layer layer{file, YamlMap(config_detail::load_yaml_file(file), file, "")};
    layer.root.reject_unknown_keys(file_keys());
    if (!layer.root.has("base")) {
      chain.push_back(layer);
      return chain;
    }
    const fs::path base = fs::path(file).parent_path() / layer.root.text("base");
    if (std::find(visited.begin(), visited.end(), canonical_or_absolute(base)) != visited.end()) {
      layer.root.fail("base", "base files form a cycle: " + describe_chain(chain, file, base.string()));
    }
    std::error_code ec;
    if (!fs::exists(base, ec)) layer.root.fail("base", "base file '" + base.string() + "' not found");
    chain.push_back(layer);
    file = base.string();
  }
}

/// Sets the dimensions `layer` gives; a base layer (no `base` key) must give all of them.
void apply_dimensions(const Layer& layer, bool is_base, Merged& merged) {
  for (std::size_t i = 0; i < kDimensionKeys.size(); ++i) {
    const std::string key = kDimensionKeys[i].name;
    if (!layer.root.has(key)) {
      if (is_base) {
        throw ConfigError(layer.file, key, "missing: a field file without 'base' must set every dimension");
      }
      continue;
    }
    const double value = layer.root.number(key);
    if (value <= 0.0) {
      layer.root.fail(key, "must be a positive length in metres, got " + layer.root.value(key).Scalar());
    }
    merged.config.dimensions.*kDimensionKeys[i].member = value;
    merged.source[i] = layer.file;
  }
}

std::string valid_landmark_types() {
  std::string out;
  for (int i = 0; i < kLandmarkTypeCount; ++i) {
    out += (i == 0 ? "" : ", ") + std::string(to_string(static_cast<LandmarkType>(i)));
  }
  return out;
}

NamedLandmark read_landmark(const YamlMap& entry) {
  entry.reject_unknown_keys(kLandmarkKeys);
  for (const std::string& key : kLandmarkKeys) {
    if (!entry.has(key)) {
      throw ConfigError(entry.file(), entry.key_path(key),
                        "missing: every extra landmark needs name, type, x, y");
    }
  }
  NamedLandmark out;
  out.name = entry.text("name");
  const std::string type = entry.text("type");
  const std::optional<LandmarkType> parsed = landmark_type_from_string(type);
  if (!parsed) {
    entry.fail("type", "unknown landmark type '" + type + "', expected one of " + valid_landmark_types());
  }
  out.landmark.type = *parsed;
  out.landmark.p_world = Eigen::Vector2d(entry.number("x"), entry.number("y"));
  return out;
}

std::vector<NamedLandmark> read_extra_landmarks(const YamlMap& root) {
  const YAML::Node list = root.value("extra_landmarks");
  if (list.IsNull()) return {};
  if (!list.IsSequence()) {
    root.fail("extra_landmarks", "expected a list of landmarks, got " + config_detail::describe(list));
  }
  std::vector<NamedLandmark> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlMap entry(list[i], root.file(), "extra_landmarks[" + std::to_string(i) + "]");
    out.push_back(read_landmark(entry));
    if (!names.insert(out.back().name).second) {
      entry.fail("name", "duplicate extra landmark name '" + out.back().name + "'");
    }
  }
  return out;
}

/// The optional `placements` section: each key it sets replaces the default derived from the
/// dimensions (default_placements), so it is read after the dimensions are merged.
GamePlacements read_placements(const YamlMap& placements, const FieldDimensions& dims) {
  placements.reject_unknown_keys({"reentry_x", "shootout_striker", "shootout_goalkeeper"});
  GamePlacements out = default_placements(dims);
  if (placements.has("reentry_x")) {
    out.reentry_x = placements.numbers("reentry_x");
    if (out.reentry_x.empty()) placements.fail("reentry_x", "expected at least one x");
    for (const double x : out.reentry_x)
      if (x > 0.0 || x < -dims.field_length / 2.0)
        placements.fail("reentry_x", "x = " + std::to_string(x) + " is not in the own half [" +
                                         std::to_string(-dims.field_length / 2.0) + ", 0]");
  }
  if (placements.has("shootout_striker"))
    out.shootout_striker = config_detail::read_pose(placements, "shootout_striker");
  if (placements.has("shootout_goalkeeper"))
    out.shootout_goalkeeper = config_detail::read_pose(placements, "shootout_goalkeeper");
  return out;
}

/// Turns validate()'s findings into one ConfigError: the first names the key, the rest follow.
void check_dimensions(const std::string& file, const Merged& merged) {
  const std::vector<DimensionError> errors = validate(merged.config.dimensions);
  if (errors.empty()) return;
  auto provenance = [&](const std::string& key) -> std::string {
    for (std::size_t i = 0; i < kDimensionKeys.size(); ++i) {
      if (key != kDimensionKeys[i].name || merged.source[i] == file) continue;
      std::ostringstream value;
      value << merged.config.dimensions.*kDimensionKeys[i].member;
      return " (value " + value.str() + " from " + merged.source[i] + ")";
    }
    return "";
  };
  std::string reason = errors.front().reason + provenance(errors.front().key);
  for (std::size_t i = 1; i < errors.size(); ++i) {
    reason += "; also key '" + errors[i].key + "': " + errors[i].reason + provenance(errors[i].key);
  }
  throw ConfigError(file, errors.front().key, reason);
}

}  // namespace

FieldConfig load_field_config(const std::string& path) {
  const std::vector<Layer> chain = load_chain(path);
  Merged merged;
  std::optional<YamlMap> placements;  // the nearest file's section: it replaces the bases'
  for (auto layer = chain.rbegin(); layer != chain.rend(); ++layer) {
    apply_dimensions(*layer, layer == chain.rbegin(), merged);
    if (layer->root.has("extra_landmarks")) merged.config.extra_landmarks = read_extra_landmarks(layer->root);
    if (layer->root.has("placements")) placements = layer->root.map("placements");
  }
  const YamlMap& top = chain.front().root;
  merged.config.name = top.has("name") ? top.text("name") : fs::path(path).stem().string();
  check_dimensions(path, merged);
  merged.config.placements = placements ? read_placements(*placements, merged.config.dimensions)
                                        : default_placements(merged.config.dimensions);
  return merged.config;
}

FieldMap load_field_map(const std::string& path) {
  const FieldConfig config = load_field_config(path);
  // Names must stay unique (FieldMap::find): check the extras against the derived names first, so
  // that a clash is reported as a config error naming the key.
  const FieldMap derived = FieldMap::from_dimensions(config.dimensions);
  for (std::size_t i = 0; i < config.extra_landmarks.size(); ++i) {
    const std::string& name = config.extra_landmarks[i].name;
    if (derived.find(name) >= 0) {
      throw ConfigError(path, "extra_landmarks[" + std::to_string(i) + "].name",
                        "'" + name + "' is already the name of a landmark derived from the dimensions");
    }
  }
  return FieldMap::from_dimensions(config.dimensions, config.extra_landmarks);
}

}  // namespace ilm
