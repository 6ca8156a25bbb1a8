#pragma once
// The landmark map derived from the field's dimensions (RoboCup Humanoid League rules).

#include <string>
#include <vector>

#include "ilm/core/model/landmark.hpp"

namespace ilm {

/// Field dimensions [m]. Every one is a user-editable key in config/field/*.yaml.
struct FieldDimensions {
  double field_length = 14.0;           ///< touch line length, goal line to goal line
  double field_width = 9.0;             ///< goal line length, touch line to touch line
  double goal_width = 2.6;              ///< between the goal posts' centres
  double goal_area_length = 1.0;        ///< depth of the goal area from the goal line
  double goal_area_width = 4.0;         ///< along the goal line
  double penalty_mark_distance = 2.1;   ///< from the goal line
  double centre_circle_diameter = 3.0;  ///<
  double penalty_area_length = 3.0;     ///< depth of the penalty area from the goal line
  double penalty_area_width = 6.0;      ///< along the goal line

  static FieldDimensions adult_size() { return {}; }
  static FieldDimensions kid_size() { return {9.0, 6.0, 2.6, 1.0, 3.0, 1.5, 1.5, 2.0, 5.0}; }
};

/// One problem found by validate(): the dimension key and why it is wrong.
struct DimensionError {
  std::string key;
  std::string reason;
};

/// Checks that every dimension is positive and finite and that the markings fit inside each other
/// (goal inside goal area inside penalty area inside the field, circle and mark inside the field).
std::vector<DimensionError> validate(const FieldDimensions& dims);

/// A named, typed map point. `name` is stable across venues (for example "goal_post_opp_left").
struct NamedLandmark {
  Landmark landmark;
  std::string name;
};

/// The landmark map. Ids are indices into `landmarks` and stable for given dimensions and extras.
class FieldMap {
 public:
  FieldMap() = default;
  /// Derives every L, T, X and goal post from the dimensions (which must pass validate()), then
  /// appends `extra` landmarks (venue-specific features) with the following ids.
  static FieldMap from_dimensions(const FieldDimensions& dims, const std::vector<NamedLandmark>& extra = {});

  const FieldDimensions& dimensions() const { return dims_; }
  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  const std::string& name(int id) const { return names_.at(id); }
  int size() const { return static_cast<int>(landmarks_.size()); }
  int count(LandmarkType type) const;
  /// Id of the landmark called `name`, or -1.
  int find(const std::string& name) const;

 private:
  void add(LandmarkType type, double x, double y, std::string name);

  FieldDimensions dims_;
  std::vector<Landmark> landmarks_;
  std::vector<std::string> names_;
};

}  // namespace ilm
