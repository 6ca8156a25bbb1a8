// The landmark map derived from the field dimensions (RoboCup Humanoid League rules): counts per
// type, positions checked by hand against the rules, stable ids and names, point symmetry, and
// validation of the dimensions.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ilm/core/model/field_map.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

constexpr double kExact = 1e-12;

/// True when the map holds a landmark of `type` at (x, y).
bool has_landmark(const FieldMap& map, LandmarkType type, double x, double y) {
  for (const Landmark& l : map.landmarks())
    if (l.type == type && (l.p_world - Eigen::Vector2d(x, y)).norm() < kExact) return true;
  return false;
}

/// True when (x, y) is a landmark of `type` in all four quadrants (+-x, +-y).
bool has_in_all_quadrants(const FieldMap& map, LandmarkType type, double x, double y) {
  return has_landmark(map, type, x, y) && has_landmark(map, type, -x, y) && has_landmark(map, type, x, -y) &&
         has_landmark(map, type, -x, -y);
}

bool reports_key(const std::vector<DimensionError>& errors, const std::string& key) {
  for (const auto& e : errors)
    if (e.key == key) return true;
  return false;
}

struct SizeCase {
  const char* name;
  FieldDimensions dims;
};

class FieldMapCounts : public ::testing::TestWithParam<SizeCase> {};

TEST_P(FieldMapCounts, Has31LandmarksOfEachExpectedType) {
  const FieldMap map = FieldMap::from_dimensions(GetParam().dims);
  EXPECT_EQ(map.size(), 31);
  EXPECT_EQ(map.count(LandmarkType::L), 12);
  EXPECT_EQ(map.count(LandmarkType::T), 10);
  EXPECT_EQ(map.count(LandmarkType::X), 5);
  EXPECT_EQ(map.count(LandmarkType::GoalPost), 4);
}

TEST_P(FieldMapCounts, IdsAreIndicesInOrder) {
  const FieldMap map = FieldMap::from_dimensions(GetParam().dims);
  ASSERT_EQ(static_cast<int>(map.landmarks().size()), map.size());
  for (int i = 0; i < map.size(); ++i) EXPECT_EQ(map.landmarks()[i].id, i);
}

TEST_P(FieldMapCounts, TwoBuildsGiveIdenticalMaps) {
  const FieldMap a = FieldMap::from_dimensions(GetParam().dims);
  const FieldMap b = FieldMap::from_dimensions(GetParam().dims);
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.landmarks()[i].type, b.landmarks()[i].type) << "id " << i;
    EXPECT_EQ(a.landmarks()[i].p_world, b.landmarks()[i].p_world) << "id " << i;
    EXPECT_EQ(a.name(i), b.name(i)) << "id " << i;
  }
}

TEST_P(FieldMapCounts, NamesAreUniqueAndFindReturnsTheId) {
  const FieldMap map = FieldMap::from_dimensions(GetParam().dims);
  std::set<std::string> names;
  for (int i = 0; i < map.size(); ++i) {
    EXPECT_FALSE(map.name(i).empty()) << "id " << i;
    EXPECT_TRUE(names.insert(map.name(i)).second) << "duplicate name " << map.name(i);
    EXPECT_EQ(map.find(map.name(i)), i);
  }
  EXPECT_EQ(map.find("no_such_landmark"), -1);
}

TEST_P(FieldMapCounts, IsPointSymmetricThroughTheCentre) {
  const FieldMap map = FieldMap::from_dimensions(GetParam().dims);
  for (const Landmark& l : map.landmarks())
    EXPECT_TRUE(has_landmark(map, l.type, -l.p_world.x(), -l.p_world.y()))
        << map.name(l.id) << " at (" << l.p_world.transpose() << ") has no mirror image";
}

TEST_P(FieldMapCounts, EveryLandmarkIsOnTheField) {
  const FieldMap map = FieldMap::from_dimensions(GetParam().dims);
  const FieldDimensions& d = GetParam().dims;
  for (const Landmark& l : map.landmarks()) {
    EXPECT_LE(std::abs(l.p_world.x()), d.field_length / 2.0 + kExact) << map.name(l.id);
    EXPECT_LE(std::abs(l.p_world.y()), d.field_width / 2.0 + kExact) << map.name(l.id);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, FieldMapCounts,
                         ::testing::Values(SizeCase{"AdultSize", FieldDimensions::adult_size()},
                                           SizeCase{"KidSize", FieldDimensions::kid_size()}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(FieldMapAdultSize, PositionsMatchTheRules) {
  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::L, 7.0, 4.5)) << "field corners";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::L, 6.0, 2.0)) << "goal-area corners (7 - 1, 4 / 2)";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::L, 4.0, 3.0)) << "penalty-area corners (7 - 3, 6 / 2)";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::T, 7.0, 2.0)) << "goal-area lines on the goal line";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::T, 7.0, 3.0)) << "penalty-area lines on the goal line";
  EXPECT_TRUE(has_landmark(map, LandmarkType::T, 0.0, 4.5)) << "halfway line on the left touch line";
  EXPECT_TRUE(has_landmark(map, LandmarkType::T, 0.0, -4.5)) << "halfway line on the right touch line";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, 4.9, 0.0)) << "penalty mark 7 - 2.1";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, -4.9, 0.0)) << "own penalty mark";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, 0.0, 0.0)) << "centre mark";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, 0.0, 1.5)) << "centre circle crossing";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, 0.0, -1.5)) << "centre circle crossing";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::GoalPost, 7.0, 1.3)) << "goal posts";
}

TEST(FieldMapKidSize, PositionsMatchTheRules) {
  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::kid_size());
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::L, 4.5, 3.0)) << "field corners";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::L, 3.5, 1.5)) << "goal-area corners (4.5 - 1, 3 / 2)";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::L, 2.5, 2.5))
      << "penalty-area corners (4.5 - 2, 5 / 2)";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, 3.0, 0.0)) << "penalty mark 4.5 - 1.5";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, -3.0, 0.0)) << "own penalty mark";
  EXPECT_TRUE(has_landmark(map, LandmarkType::X, 0.0, 0.75)) << "centre circle crossing";
  EXPECT_TRUE(has_in_all_quadrants(map, LandmarkType::GoalPost, 4.5, 1.3)) << "goal posts";
}

TEST(FieldMapExtras, AreAppendedWithTheNextIds) {
  const FieldMap base = FieldMap::from_dimensions(FieldDimensions::adult_size());
  const std::vector<NamedLandmark> extra = {{{-1, LandmarkType::GoalPost, {7.6, 0.0}}, "flag_opp"},
                                            {{-1, LandmarkType::X, {-2.0, 1.0}}, "marker_own"}};
  const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size(), extra);
  ASSERT_EQ(map.size(), base.size() + 2);
  for (int i = 0; i < base.size(); ++i) {
    EXPECT_EQ(map.landmarks()[i].p_world, base.landmarks()[i].p_world);
    EXPECT_EQ(map.name(i), base.name(i));
  }
  for (int k = 0; k < 2; ++k) {
    const int id = base.size() + k;
    EXPECT_EQ(map.landmarks()[id].id, id);
    EXPECT_EQ(map.landmarks()[id].type, extra[k].landmark.type);
    EXPECT_EQ(map.landmarks()[id].p_world, extra[k].landmark.p_world);
    EXPECT_EQ(map.name(id), extra[k].name);
    EXPECT_EQ(map.find(extra[k].name), id);
  }
  EXPECT_EQ(map.count(LandmarkType::GoalPost), 5);
}

TEST(FieldDimensionsValidate, StandardSizesAreValid) {
  EXPECT_TRUE(validate(FieldDimensions::adult_size()).empty());
  EXPECT_TRUE(validate(FieldDimensions::kid_size()).empty());
}

// Every key, set to a value that is not a positive finite number of metres.
struct BadValueCase {
  std::string key;
  double FieldDimensions::*member;
  std::string value_name;
  double value;
};

std::vector<BadValueCase> bad_value_cases() {
  const std::vector<std::pair<std::string, double FieldDimensions::*>> keys = {
      {"field_length", &FieldDimensions::field_length},
      {"field_width", &FieldDimensions::field_width},
      {"goal_width", &FieldDimensions::goal_width},
      {"goal_area_length", &FieldDimensions::goal_area_length},
      {"goal_area_width", &FieldDimensions::goal_area_width},
      {"penalty_mark_distance", &FieldDimensions::penalty_mark_distance},
      {"centre_circle_diameter", &FieldDimensions::centre_circle_diameter},
      {"penalty_area_length", &FieldDimensions::penalty_area_length},
      {"penalty_area_width", &FieldDimensions::penalty_area_width}};
  const std::vector<std::pair<std::string, double>> values = {
      {"Negative", -1.0},
      {"Zero", 0.0},
      {"NaN", std::numeric_limits<double>::quiet_NaN()},
      {"Infinite", std::numeric_limits<double>::infinity()}};
  std::vector<BadValueCase> cases;
  for (const auto& [key, member] : keys)
    for (const auto& [value_name, value] : values) cases.push_back({key, member, value_name, value});
  return cases;
}

class FieldDimensionsBadValue : public ::testing::TestWithParam<BadValueCase> {};

TEST_P(FieldDimensionsBadValue, ReportsTheKeyAndFromDimensionsThrows) {
  FieldDimensions dims = FieldDimensions::adult_size();
  dims.*(GetParam().member) = GetParam().value;
  const auto errors = validate(dims);
  EXPECT_TRUE(reports_key(errors, GetParam().key)) << "errors: " << errors.size();
  for (const auto& e : errors) EXPECT_FALSE(e.reason.empty()) << e.key;
  EXPECT_THROW(FieldMap::from_dimensions(dims), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(EveryKey, FieldDimensionsBadValue, ::testing::ValuesIn(bad_value_cases()),
                         [](const auto& test_info) {
                           return test_info.param.key + "_" + test_info.param.value_name;
                         });

// Markings that do not nest: each is valid on its own, but too big for what contains it.
struct NestingCase {
  const char* name;
  const char* key;
  double FieldDimensions::*member;
  double value;
};

class FieldDimensionsBadNesting : public ::testing::TestWithParam<NestingCase> {};

TEST_P(FieldDimensionsBadNesting, ReportsTheKeyAndFromDimensionsThrows) {
  FieldDimensions dims = FieldDimensions::adult_size();
  dims.*(GetParam().member) = GetParam().value;
  const auto errors = validate(dims);
  EXPECT_TRUE(reports_key(errors, GetParam().key)) << "errors: " << errors.size();
  EXPECT_THROW(FieldMap::from_dimensions(dims), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(AdultSize, FieldDimensionsBadNesting,
                         ::testing::Values(NestingCase{"GoalWiderThanGoalArea", "goal_width",
                                                       &FieldDimensions::goal_width, 4.5},
                                           NestingCase{"GoalAreaWiderThanPenaltyArea", "goal_area_width",
                                                       &FieldDimensions::goal_area_width, 6.5},
                                           NestingCase{"PenaltyAreaWiderThanField", "penalty_area_width",
                                                       &FieldDimensions::penalty_area_width, 9.5},
                                           NestingCase{"PenaltyMarkBeyondTheHalf", "penalty_mark_distance",
                                                       &FieldDimensions::penalty_mark_distance, 7.5}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace ilm
