#pragma once
// Field description files (config/field/*.yaml) -> FieldDimensions and the landmark map.
//
// A base file sets every FieldDimensions key (field_length, field_width, goal_width,
// goal_area_length, goal_area_width, penalty_mark_distance, centre_circle_diameter,
// penalty_area_length, penalty_area_width) in metres, plus optional `name`, `extra_landmarks` and
// `placements` (reentry_x, shootout_striker, shootout_goalkeeper: ilm/core/game/game_placements.hpp).
// A venue file says `base: <file>` (relative to the venue file's directory) and sets only the keys
// it changes; bases may chain (cycles are errors). `extra_landmarks` replaces the base's list when
// given. `name` is not inherited: it defaults to the loaded file's stem.
//
// Every problem throws ilm::ConfigError naming the file, the key and the reason: a missing or
// malformed file, an unknown key, a missing, non-numeric, non-finite or non-positive dimension,
// dimensions that do not fit inside each other (ilm::validate), an unknown landmark type.

#include <string>
#include <vector>

#include "ilm/config/config_error.hpp"
#include "ilm/core/game/game_placements.hpp"
#include "ilm/core/model/field_map.hpp"

namespace ilm {

struct FieldConfig {
  FieldDimensions dimensions;
  /// Venue-specific landmarks, appended to the derived ones (ids follow them, in file order).
  std::vector<NamedLandmark> extra_landmarks;
  /// Where the rules put a robot (re-entry after a penalty, the shoot-out): the optional
  /// `placements` section, each key defaulting to default_placements(dimensions).
  GamePlacements placements;
  std::string name;
};

/// Reads a field file (and its base chain) and validates the merged dimensions.
FieldConfig load_field_config(const std::string& path);

/// load_field_config, then FieldMap::from_dimensions. Also rejects an extra landmark whose name
/// is already taken by a derived landmark.
FieldMap load_field_map(const std::string& path);

}  // namespace ilm
