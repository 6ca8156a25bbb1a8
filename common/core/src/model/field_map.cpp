#include "ilm/core/model/field_map.hpp"

#include <cmath>
#include <stdexcept>

namespace ilm {
namespace {

void require_positive(std::vector<DimensionError>& errors, const char* key, double value) {
  if (!std::isfinite(value) || value <= 0.0)
    errors.push_back({key, "must be a positive finite number of metres"});
}

void require_less(std::vector<DimensionError>& errors, const char* key, double value, double bound,
                  const std::string& bound_description) {
  if (std::isfinite(value) && std::isfinite(bound) && !(value < bound))
    errors.push_back({key, "must be less than " + bound_description});
}

}  // namespace

std::vector<DimensionError> validate(const FieldDimensions& d) {
  std::vector<DimensionError> errors;
  require_positive(errors, "field_length", d.field_length);
  require_positive(errors, "field_width", d.field_width);
  require_positive(errors, "goal_width", d.goal_width);
  require_positive(errors, "goal_area_length", d.goal_area_length);
  require_positive(errors, "goal_area_width", d.goal_area_width);
  require_positive(errors, "penalty_mark_distance", d.penalty_mark_distance);
  require_positive(errors, "centre_circle_diameter", d.centre_circle_diameter);
  require_positive(errors, "penalty_area_length", d.penalty_area_length);
  require_positive(errors, "penalty_area_width", d.penalty_area_width);
  if (!errors.empty()) return errors;

  // Nesting of the markings: goal inside goal area inside penalty area inside the field half.
  require_less(errors, "goal_width", d.goal_width, d.goal_area_width, "goal_area_width");
  require_less(errors, "goal_area_width", d.goal_area_width, d.penalty_area_width, "penalty_area_width");
  require_less(errors, "goal_area_length", d.goal_area_length, d.penalty_area_length, "penalty_area_length");
  require_less(errors, "penalty_area_width", d.penalty_area_width, d.field_width, "field_width");
  require_less(errors, "penalty_area_length", d.penalty_area_length, d.field_length / 2.0,
               "half the field_length");
  require_less(errors, "penalty_mark_distance", d.penalty_mark_distance, d.field_length / 2.0,
               "half the field_length");
  // The circle may not reach the goal lines or the touch lines.
  require_less(errors, "centre_circle_diameter", d.centre_circle_diameter, d.field_width, "field_width");
  require_less(errors, "centre_circle_diameter", d.centre_circle_diameter / 2.0,
               d.field_length / 2.0 - d.penalty_area_length,
               "twice the distance from the halfway line to "
               "the penalty area");
  return errors;
}

void FieldMap::add(LandmarkType type, double x, double y, std::string name) {
  landmarks_.push_back({static_cast<int>(landmarks_.size()), type, {x, y}});
  names_.push_back(std::move(name));
}

FieldMap FieldMap::from_dimensions(const FieldDimensions& d, const std::vector<NamedLandmark>& extra) {
  const auto errors = validate(d);
  if (!errors.empty())
    throw std::invalid_argument("field dimension '" + errors.front().key + "' " + errors.front().reason);
  FieldMap map;
  map.dims_ = d;
  const double gx = d.field_length / 2.0;  // goal line x
  const double sy = d.field_width / 2.0;   // touch line y
  // Sides: "opp" is x > 0 (the opponent goal), "own" is x < 0; "left" is y > 0 seen from the own goal.
  struct Side {
    const char* name;
    double sign;
  };
  const Side halves[] = {{"own", -1.0}, {"opp", 1.0}};
  const Side lateral[] = {{"right", -1.0}, {"left", 1.0}};

  // L corners: field corners, and the inner corners of the goal and penalty areas.
  for (const auto& h : halves)
    for (const auto& s : lateral) {
      const std::string suffix = std::string(h.name) + "_" + s.name;
      map.add(LandmarkType::L, h.sign * gx, s.sign * sy, "field_corner_" + suffix);
      map.add(LandmarkType::L, h.sign * (gx - d.goal_area_length), s.sign * d.goal_area_width / 2.0,
              "goal_area_corner_" + suffix);
      map.add(LandmarkType::L, h.sign * (gx - d.penalty_area_length), s.sign * d.penalty_area_width / 2.0,
              "penalty_area_corner_" + suffix);
    }
  // T junctions: goal-area and penalty-area lines meeting the goal line, halfway line meeting the
  // touch lines.
  for (const auto& h : halves)
    for (const auto& s : lateral) {
      const std::string suffix = std::string(h.name) + "_" + s.name;
      map.add(LandmarkType::T, h.sign * gx, s.sign * d.goal_area_width / 2.0, "goal_area_junction_" + suffix);
      map.add(LandmarkType::T, h.sign * gx, s.sign * d.penalty_area_width / 2.0,
              "penalty_area_junction_" + suffix);
    }
  for (const auto& s : lateral)
    map.add(LandmarkType::T, 0.0, s.sign * sy, std::string("halfway_junction_") + s.name);
  // X crosses: penalty marks, centre mark, the centre circle's crossings of the halfway line.
  for (const auto& h : halves)
    map.add(LandmarkType::X, h.sign * (gx - d.penalty_mark_distance), 0.0,
            std::string("penalty_mark_") + h.name);
  map.add(LandmarkType::X, 0.0, 0.0, "centre_mark");
  for (const auto& s : lateral)
    map.add(LandmarkType::X, 0.0, s.sign * d.centre_circle_diameter / 2.0,
            std::string("centre_circle_cross_") + s.name);
  // Goal posts on the goal lines.
  for (const auto& h : halves)
    for (const auto& s : lateral)
      map.add(LandmarkType::GoalPost, h.sign * gx, s.sign * d.goal_width / 2.0,
              std::string("goal_post_") + h.name + "_" + s.name);

  for (const auto& e : extra) {
    if (!is_valid(e.landmark.type) || !e.landmark.p_world.allFinite())
      throw std::invalid_argument("extra landmark '" + e.name + "' has an invalid type or position");
    if (map.find(e.name) >= 0)
      throw std::invalid_argument("extra landmark name '" + e.name + "' is already used");
    map.add(e.landmark.type, e.landmark.p_world.x(), e.landmark.p_world.y(), e.name);
  }
  return map;
}

int FieldMap::count(LandmarkType type) const {
  int n = 0;
  for (const auto& l : landmarks_) n += l.type == type ? 1 : 0;
  return n;
}

int FieldMap::find(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace ilm
