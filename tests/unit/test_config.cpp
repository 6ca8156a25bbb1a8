// The YAML config layer: shipped files load with the documented values, venue files override a
// base, and every bad file gives a ConfigError naming the file, the key and the reason.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "ilm/config/config_error.hpp"
#include "ilm/config/field_config.hpp"
#include "ilm/config/solver_config.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kSourceDir = ILM_SOURCE_DIR;
const std::string kFieldDir = kSourceDir + "/config/field/";

/// Every dimension key of a valid AdultSize base file, one per line.
const std::string kAdultDimensions =
    "field_length: 14.0\n"
    "field_width: 9.0\n"
    "goal_width: 2.6\n"
    "goal_area_length: 1.0\n"
    "goal_area_width: 4.0\n"
    "penalty_mark_distance: 2.1\n"
    "centre_circle_diameter: 3.0\n"
    "penalty_area_length: 3.0\n"
    "penalty_area_width: 6.0\n";

/// kAdultDimensions with the line of `key` replaced by `line` (or dropped when `line` is empty).
std::string adult_with(const std::string& key, const std::string& line) {
  std::string text = kAdultDimensions;
  const std::size_t begin = text.find(key + ":");
  const std::size_t end = text.find('\n', begin) + 1;
  text.replace(begin, end - begin, line.empty() ? "" : line + "\n");
  return text;
}

/// Runs `load`, which must throw a ConfigError, and returns it.
ConfigError expect_error(const std::function<void()>& load) {
  try {
    load();
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", "", "");
}

/// The message names the file and the key and gives a reason containing `reason`.
void expect_message(const ConfigError& error, const std::string& file, const std::string& key,
                    const std::string& reason) {
  EXPECT_EQ(error.file(), file);
  EXPECT_EQ(error.key(), key);
  EXPECT_THAT(error.reason(), HasSubstr(reason));
  EXPECT_THAT(error.what(), HasSubstr(file));
  if (!key.empty()) {
    EXPECT_THAT(error.what(), HasSubstr("key '" + key + "'"));
  }
  EXPECT_THAT(error.what(), HasSubstr(reason));
}

ConfigError field_error(const std::string& path) {
  return expect_error([&] { load_field_config(path); });
}

ConfigError solver_error(const std::string& path) {
  return expect_error([&] { load_solver_config(path); });
}

void expect_dimensions(const FieldDimensions& actual, const FieldDimensions& expected) {
  EXPECT_DOUBLE_EQ(actual.field_length, expected.field_length);
  EXPECT_DOUBLE_EQ(actual.field_width, expected.field_width);
  EXPECT_DOUBLE_EQ(actual.goal_width, expected.goal_width);
  EXPECT_DOUBLE_EQ(actual.goal_area_length, expected.goal_area_length);
  EXPECT_DOUBLE_EQ(actual.goal_area_width, expected.goal_area_width);
  EXPECT_DOUBLE_EQ(actual.penalty_mark_distance, expected.penalty_mark_distance);
  EXPECT_DOUBLE_EQ(actual.centre_circle_diameter, expected.centre_circle_diameter);
  EXPECT_DOUBLE_EQ(actual.penalty_area_length, expected.penalty_area_length);
  EXPECT_DOUBLE_EQ(actual.penalty_area_width, expected.penalty_area_width);
}

TEST(ConfigError, FormatsFileKeyAndReason) {
  const ConfigError with_key("a.yaml", "outliers.seed", "must be an integer");
  EXPECT_STREQ(with_key.what(), "a.yaml: key 'outliers.seed': must be an integer");
  const ConfigError without_key("a.yaml", "", "file not found");
  EXPECT_STREQ(without_key.what(), "a.yaml: file not found");
}

// --- field files -------------------------------------------------------------------------------

TEST(FieldConfig, ShippedAdultSizeMatchesTheRules) {
  const FieldConfig config = load_field_config(kFieldDir + "adult_size.yaml");
  EXPECT_EQ(config.name, "adult_size");
  EXPECT_TRUE(config.extra_landmarks.empty());
  expect_dimensions(config.dimensions, {14.0, 9.0, 2.6, 1.0, 4.0, 2.1, 3.0, 3.0, 6.0});
  expect_dimensions(config.dimensions, FieldDimensions::adult_size());
}

TEST(FieldConfig, ShippedKidSizeMatchesTheRules) {
  const FieldConfig config = load_field_config(kFieldDir + "kid_size.yaml");
  EXPECT_EQ(config.name, "kid_size");
  expect_dimensions(config.dimensions, {9.0, 6.0, 2.6, 1.0, 3.0, 1.5, 1.5, 2.0, 5.0});
  expect_dimensions(config.dimensions, FieldDimensions::kid_size());
}

TEST(FieldConfig, ShippedVenueExampleOverridesItsBase) {
  const FieldConfig config = load_field_config(kFieldDir + "venue_example.yaml");
  EXPECT_EQ(config.name, "venue_example");
  FieldDimensions expected = FieldDimensions::adult_size();
  expected.field_length = 13.9;
  expected.field_width = 8.9;
  expect_dimensions(config.dimensions, expected);
}

TEST(FieldConfig, VenueChainOverridesOnlyTheKeysItSets) {
  const TempDir dir;
  dir.write("base.yaml", "name: base\n" + kAdultDimensions);
  dir.write("middle.yaml", "base: base.yaml\nfield_length: 13.5\ngoal_width: 2.5\n");
  const std::string venue = dir.write("venue.yaml", "base: middle.yaml\nfield_length: 13.8\n");
  const FieldConfig config = load_field_config(venue);
  EXPECT_EQ(config.name, "venue");  // not inherited: the loaded file's stem
  FieldDimensions expected = FieldDimensions::adult_size();
  expected.field_length = 13.8;
  expected.goal_width = 2.5;
  expect_dimensions(config.dimensions, expected);
}

TEST(FieldConfig, ExtraLandmarksAreAppendedToTheMap) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", kAdultDimensions +
                                                       "extra_landmarks:\n"
                                                       "  - {name: pole_a, type: goalpost, x: 0.5, y: 5.5}\n"
                                                       "  - {name: corner_b, type: L, x: -7.5, y: -5.0}\n");
  const FieldConfig config = load_field_config(path);
  ASSERT_EQ(config.extra_landmarks.size(), 2u);
  EXPECT_EQ(config.extra_landmarks[0].name, "pole_a");
  EXPECT_EQ(config.extra_landmarks[0].landmark.type, LandmarkType::GoalPost);
  EXPECT_DOUBLE_EQ(config.extra_landmarks[1].landmark.p_world.x(), -7.5);
  EXPECT_DOUBLE_EQ(config.extra_landmarks[1].landmark.p_world.y(), -5.0);

  const FieldMap map = load_field_map(path);
  const int derived = FieldMap::from_dimensions(FieldDimensions::adult_size()).size();
  ASSERT_EQ(map.size(), derived + 2);
  EXPECT_EQ(map.find("pole_a"), derived);
  EXPECT_EQ(map.find("corner_b"), derived + 1);
  EXPECT_EQ(map.landmarks()[static_cast<std::size_t>(derived + 1)].type, LandmarkType::L);
}

TEST(FieldConfigErrors, MissingKeyInBaseFile) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", adult_with("goal_width", ""));
  expect_message(field_error(path), path, "goal_width", "missing");
}

TEST(FieldConfigErrors, NegativeSize) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", adult_with("field_width", "field_width: -9.0"));
  expect_message(field_error(path), path, "field_width", "must be a positive length");
}

TEST(FieldConfigErrors, NonNumericAndNonFiniteValues) {
  const TempDir dir;
  const std::string text = dir.write("text.yaml", adult_with("goal_width", "goal_width: wide"));
  expect_message(field_error(text), text, "goal_width", "expected a number, got 'wide'");
  const std::string inf = dir.write("inf.yaml", adult_with("goal_width", "goal_width: .inf"));
  expect_message(field_error(inf), inf, "goal_width", "must be finite");
  const std::string empty = dir.write("empty.yaml", adult_with("goal_width", "goal_width:"));
  expect_message(field_error(empty), empty, "goal_width", "got no value");
}

TEST(FieldConfigErrors, InconsistentSizes) {
  const TempDir dir;  // penalty area narrower than the goal area
  const std::string path =
      dir.write("field.yaml", adult_with("penalty_area_width", "penalty_area_width: 3.5"));
  expect_message(field_error(path), path, "goal_area_width", "must be less than penalty_area_width");
}

TEST(FieldConfigErrors, InconsistentVenueNamesTheLoadedFileAndTheBase) {
  const TempDir dir;
  const std::string base = dir.write("base.yaml", kAdultDimensions);
  const std::string venue = dir.write("venue.yaml", "base: base.yaml\npenalty_area_width: 3.5\n");
  const ConfigError error = field_error(venue);
  expect_message(error, venue, "goal_area_width", "must be less than penalty_area_width");
  EXPECT_THAT(error.reason(), HasSubstr("value 4 from " + base));
}

TEST(FieldConfigErrors, UnknownKeySuggestsTheClosestOne) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", kAdultDimensions + "goal_widht: 2.6\n");
  const ConfigError error = field_error(path);
  expect_message(error, path, "goal_widht", "unknown key");
  EXPECT_THAT(error.reason(), HasSubstr("did you mean 'goal_width'?"));
  EXPECT_THAT(error.reason(), HasSubstr("line 10"));
}

TEST(FieldConfigErrors, DuplicateKey) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", kAdultDimensions + "field_length: 13.0\n");
  expect_message(field_error(path), path, "field_length", "duplicate key");
}

TEST(FieldConfigErrors, UnknownLandmarkTypeListsTheValidTypes) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", kAdultDimensions +
                                                       "extra_landmarks:\n"
                                                       "  - {name: a, type: L, x: 0, y: 5}\n"
                                                       "  - {name: b, type: T, x: 1, y: 5}\n"
                                                       "  - {name: c, type: Y, x: 2, y: 5}\n");
  const ConfigError error = field_error(path);
  expect_message(error, path, "extra_landmarks[2].type", "unknown landmark type 'Y'");
  EXPECT_THAT(error.reason(), HasSubstr("L, T, X, goalpost"));
}

TEST(FieldConfigErrors, BadExtraLandmarkEntries) {
  const TempDir dir;
  const std::string missing =
      dir.write("missing.yaml", kAdultDimensions + "extra_landmarks:\n  - {name: a, type: L, x: 0}\n");
  expect_message(field_error(missing), missing, "extra_landmarks[0].y", "missing");
  const std::string unknown = dir.write(
      "unknown.yaml", kAdultDimensions + "extra_landmarks:\n  - {name: a, type: L, x: 0, y: 1, z: 2}\n");
  expect_message(field_error(unknown), unknown, "extra_landmarks[0].z", "unknown key");
  const std::string clash = dir.write(
      "clash.yaml", kAdultDimensions + "extra_landmarks:\n  - {name: centre_mark, type: X, x: 0, y: 1}\n");
  expect_message(expect_error([&] { load_field_map(clash); }), clash, "extra_landmarks[0].name",
                 "already the name");
}

TEST(FieldConfigErrors, MissingFile) {
  const TempDir dir;
  const std::string path = dir.path("nowhere.yaml");
  expect_message(field_error(path), path, "", "file not found");
}

TEST(FieldConfigErrors, MissingBaseFile) {
  const TempDir dir;
  const std::string venue = dir.write("venue.yaml", "base: gone.yaml\nfield_length: 13.0\n");
  const ConfigError error = field_error(venue);
  expect_message(error, venue, "base", "not found");
  EXPECT_THAT(error.reason(), HasSubstr("gone.yaml"));
}

TEST(FieldConfigErrors, MalformedYamlGivesLineAndColumn) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", "field_length: 14.0\nfield_width: [9.0\n");
  const ConfigError error = field_error(path);
  expect_message(error, path, "", "malformed YAML");
  EXPECT_THAT(error.reason(), HasSubstr("line "));
  EXPECT_THAT(error.reason(), HasSubstr("column "));
}

TEST(FieldConfigErrors, TopLevelMustBeAMap) {
  const TempDir dir;
  const std::string path = dir.write("field.yaml", "- 14.0\n- 9.0\n");
  expect_message(field_error(path), path, "", "expected a map of keys at the top level, got a list");
}

TEST(FieldConfigErrors, BaseCycle) {
  const TempDir dir;
  const std::string a = dir.write("a.yaml", "base: b.yaml\nfield_length: 13.0\n");
  const std::string b = dir.write("b.yaml", "base: a.yaml\nfield_width: 8.0\n");
  const ConfigError error = field_error(a);
  expect_message(error, b, "base", "cycle");
  EXPECT_THAT(error.reason(), HasSubstr("a.yaml -> "));

  const std::string self = dir.write("self.yaml", "base: self.yaml\n");
  expect_message(field_error(self), self, "base", "cycle");
}

// --- solver files ------------------------------------------------------------------------------

void expect_equal(const IlmConfig& actual, const IlmConfig& expected) {
  EXPECT_EQ(actual.association, expected.association);
  EXPECT_EQ(actual.matching, expected.matching);
  EXPECT_EQ(actual.assignment, expected.assignment);
  EXPECT_EQ(actual.estimator, expected.estimator);
  EXPECT_EQ(actual.max_iterations, expected.max_iterations);
  EXPECT_DOUBLE_EQ(actual.convergence_epsilon, expected.convergence_epsilon);
  EXPECT_DOUBLE_EQ(actual.max_match_distance, expected.max_match_distance);
  EXPECT_DOUBLE_EQ(actual.unmatched_cost, expected.unmatched_cost);
  EXPECT_EQ(actual.min_landmarks, expected.min_landmarks);
  EXPECT_EQ(actual.max_observations, expected.max_observations);
  EXPECT_DOUBLE_EQ(actual.duplicate_radius, expected.duplicate_radius);
  EXPECT_DOUBLE_EQ(actual.max_observation_distance, expected.max_observation_distance);
  EXPECT_DOUBLE_EQ(actual.max_mean_error, expected.max_mean_error);
  EXPECT_DOUBLE_EQ(actual.min_sigma, expected.min_sigma);
  EXPECT_EQ(actual.covariance_weighting, expected.covariance_weighting);
  EXPECT_DOUBLE_EQ(actual.min_point_sigma, expected.min_point_sigma);
  EXPECT_EQ(actual.outliers.enabled, expected.outliers.enabled);
  EXPECT_DOUBLE_EQ(actual.outliers.mean_error_threshold, expected.outliers.mean_error_threshold);
  EXPECT_DOUBLE_EQ(actual.outliers.max_residual, expected.outliers.max_residual);
  EXPECT_EQ(actual.outliers.min_landmarks_exclusive, expected.outliers.min_landmarks_exclusive);
  EXPECT_DOUBLE_EQ(actual.outliers.inlier_threshold, expected.outliers.inlier_threshold);
  EXPECT_EQ(actual.outliers.ransac_iterations, expected.outliers.ransac_iterations);
  EXPECT_EQ(actual.outliers.seed, expected.outliers.seed);
}

TEST(SolverConfig, ShippedFileEqualsTheDefaults) {
  expect_equal(load_solver_config(kSourceDir + "/config/localizer/ilm.yaml"), IlmConfig{});
}

TEST(SolverConfig, EmptyFileGivesTheDefaults) {
  const TempDir dir;
  expect_equal(load_solver_config(dir.write("empty.yaml", "")), IlmConfig{});
}

TEST(SolverConfig, EveryKeyIsApplied) {
  const TempDir dir;
  const std::string path =
      dir.write("solver.yaml",
                "association: nearest_neighbour\nmatching: separate\nassignment: hungarian\n"
                "estimator: dlt\nmax_iterations: 10\nconvergence_epsilon: 1e-6\n"
                "max_match_distance: 1.5\nunmatched_cost: 2\nmin_landmarks: 3\n"
                "max_observations: 128\nduplicate_radius: 0.1\nmax_observation_distance: 30\n"
                "max_mean_error: 0.8\n"
                "min_sigma: 0.02\ncovariance_weighting: false\nmin_point_sigma: 0.05\n"
                "outliers:\n  enabled: false\n"
                "  mean_error_threshold: 0.4\n  max_residual: 1.2\n  min_landmarks_exclusive: 6\n"
                "  inlier_threshold: 0.3\n  ransac_iterations: 100\n  seed: 4294967295\n");
  IlmConfig expected;
  expected.association = Association::NearestNeighbour;
  expected.matching = MatchingMode::Separate;
  expected.assignment = AssignmentMethod::Hungarian;
  expected.estimator = PoseEstimator::Dlt;
  expected.max_iterations = 10;
  expected.convergence_epsilon = 1e-6;
  expected.max_match_distance = 1.5;
  expected.unmatched_cost = 2.0;
  expected.min_landmarks = 3;
  expected.max_observations = 128;
  expected.duplicate_radius = 0.1;
  expected.max_observation_distance = 30.0;
  expected.max_mean_error = 0.8;
  expected.min_sigma = 0.02;
  expected.covariance_weighting = false;
  expected.min_point_sigma = 0.05;
  expected.outliers = {false, 0.4, 1.2, 6, 0.3, 100, 4294967295u};
  expect_equal(load_solver_config(path), expected);
  EXPECT_EQ(to_yaml(expected.association), "nearest_neighbour");
  EXPECT_EQ(to_yaml(IlmConfig{}.assignment), "jv");
}

TEST(SolverConfigErrors, BadEnumValueListsTheValidOnes) {
  const TempDir dir;
  const std::string path = dir.write("solver.yaml", "matching: all\n");
  expect_message(solver_error(path), path, "matching",
                 "unknown value 'all', expected one of separate, identical, both");
}

TEST(SolverConfigErrors, OutOfRangeValues) {
  const TempDir dir;
  const std::string observations = dir.write("observations.yaml", "max_observations: 5000\n");
  expect_message(solver_error(observations), observations, "max_observations",
                 "must be in [1, 4096], got 5000");
  const std::string iterations = dir.write("iterations.yaml", "max_iterations: 0\n");
  expect_message(solver_error(iterations), iterations, "max_iterations", "must be in [1,");
  const std::string threshold = dir.write("threshold.yaml", "outliers:\n  inlier_threshold: -0.1\n");
  expect_message(solver_error(threshold), threshold, "outliers.inlier_threshold", "must be > 0, got -0.1");
  const std::string seed = dir.write("seed.yaml", "outliers: {seed: -1}\n");
  expect_message(solver_error(seed), seed, "outliers.seed", "must be in [0, 4294967295]");
  const std::string cross = dir.write("cross.yaml", "min_landmarks: 10\nmax_observations: 8\n");
  expect_message(solver_error(cross), cross, "min_landmarks", "exceeds max_observations");
}

TEST(SolverConfigErrors, WrongTypes) {
  const TempDir dir;
  const std::string fraction = dir.write("fraction.yaml", "max_iterations: 2.5\n");
  expect_message(solver_error(fraction), fraction, "max_iterations", "expected an integer, got '2.5'");
  const std::string quoted = dir.write("quoted.yaml", "min_sigma: \"0.1\"\n");
  expect_message(solver_error(quoted), quoted, "min_sigma", "expected a number, got the quoted string '0.1'");
  const std::string flag = dir.write("flag.yaml", "outliers:\n  enabled: maybe\n");
  expect_message(solver_error(flag), flag, "outliers.enabled", "expected true or false");
  const std::string list = dir.write("list.yaml", "outliers: [1, 2]\n");
  expect_message(solver_error(list), list, "outliers", "expected a map of keys, got a list");
}

TEST(SolverConfigErrors, UnknownKeys) {
  const TempDir dir;
  const std::string top = dir.write("top.yaml", "max_iteration: 4\n");
  expect_message(solver_error(top), top, "max_iteration", "did you mean 'max_iterations'?");
  const std::string nested = dir.write("nested.yaml", "outliers:\n  threshold: 0.5\n");
  expect_message(solver_error(nested), nested, "outliers.threshold", "unknown key");
}

TEST(SolverConfigErrors, MissingAndMalformedFiles) {
  const TempDir dir;
  const std::string missing = dir.path("none.yaml");
  expect_message(solver_error(missing), missing, "", "file not found");
  const std::string malformed = dir.write("bad.yaml", "matching: both\n  assignment: jv\n");
  expect_message(solver_error(malformed), malformed, "", "malformed YAML (line 2");
}

}  // namespace
}  // namespace ilm

namespace ilm {
namespace {

TEST(FieldPlacements, DefaultsFromTheDimensionsWhenTheFileHasNone) {
  const FieldConfig config = load_field_config(kFieldDir + "adult_size.yaml");
  ASSERT_EQ(config.placements.reentry_x.size(), 1u);
  EXPECT_DOUBLE_EQ(config.placements.reentry_x[0], -(7.0 - 2.1));  // the own penalty mark's line
  EXPECT_DOUBLE_EQ(config.placements.shootout_goalkeeper.x, -7.0);
  EXPECT_DOUBLE_EQ(config.placements.shootout_striker.x, 7.0 - 2.1 - 1.0);
}

TEST(FieldPlacements, AVenueSetsReentryPointsAndShootoutPoses) {
  const TempDir dir;
  dir.write("base.yaml", "name: base\n" + kAdultDimensions);
  const std::string venue = dir.write("venue.yaml",
                                      "base: base.yaml\n"
                                      "placements:\n"
                                      "  reentry_x: [-4.9, -2.0]\n"
                                      "  shootout_striker: {x: 3.5, y: 0.2, theta: 0.1}\n");
  const FieldConfig config = load_field_config(venue);
  EXPECT_EQ(config.placements.reentry_x, (std::vector<double>{-4.9, -2.0}));
  EXPECT_DOUBLE_EQ(config.placements.shootout_striker.y, 0.2);
  EXPECT_DOUBLE_EQ(config.placements.shootout_goalkeeper.x, -7.0);  // not set: the default
}

TEST(FieldPlacementsErrors, AReentryPointOutsideTheOwnHalfNamesTheKey) {
  const TempDir dir;
  const std::string path =
      dir.write("bad.yaml", kAdultDimensions + "placements:\n  reentry_x: [-4.9, 1.0]\n");
  expect_message(field_error(path), path, "placements.reentry_x", "not in the own half");
}

TEST(FieldPlacementsErrors, AnUnknownPlacementKeyIsRefused) {
  const TempDir dir;
  const std::string path = dir.write("bad.yaml", kAdultDimensions + "placements:\n  reentry: [-4.9]\n");
  expect_message(field_error(path), path, "placements.reentry", "unknown key");
}

}  // namespace
}  // namespace ilm
