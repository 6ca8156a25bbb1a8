// The perception adapter's file: the shipped file states the defaults, every key is applied, and
// bad values name the file and the dotted key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ilm/config/perception_config.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

using ::testing::HasSubstr;

const std::string kShipped = std::string(ILM_SOURCE_DIR) + "/config/services/perception.yaml";

TEST(PerceptionConfig, ShippedFileStatesTheDefaults) {
  const DetectionFilterConfig c = load_perception_config(kShipped).filter;
  const DetectionFilterConfig d;
  EXPECT_DOUBLE_EQ(c.T_body_camera.x, d.T_body_camera.x);
  EXPECT_DOUBLE_EQ(c.T_body_camera.y, d.T_body_camera.y);
  EXPECT_DOUBLE_EQ(c.T_body_camera.theta, d.T_body_camera.theta);
  EXPECT_DOUBLE_EQ(c.min_confidence, d.min_confidence);
  EXPECT_DOUBLE_EQ(c.min_range, d.min_range);
  EXPECT_DOUBLE_EQ(c.max_range, d.max_range);
  EXPECT_DOUBLE_EQ(c.max_abs_coordinate, d.max_abs_coordinate);
  EXPECT_DOUBLE_EQ(c.max_age, d.max_age);
  EXPECT_EQ(c.validate(), "");
}

TEST(PerceptionConfig, EveryKeyIsApplied) {
  const TempDir dir;
  const DetectionFilterConfig c =
      load_perception_config(
          dir.write("p.yaml",
                    "camera:\n  x: 0.1\n  y: -0.02\n  yaw: 0.2\nmin_confidence: 0.4\n"
                    "min_range: 0.3\nmax_range: 7.5\nmax_abs_coordinate: 15\nmax_age: 0.25\n"))
          .filter;
  EXPECT_DOUBLE_EQ(c.T_body_camera.x, 0.1);
  EXPECT_DOUBLE_EQ(c.T_body_camera.y, -0.02);
  EXPECT_DOUBLE_EQ(c.T_body_camera.theta, 0.2);
  EXPECT_DOUBLE_EQ(c.min_confidence, 0.4);
  EXPECT_DOUBLE_EQ(c.min_range, 0.3);
  EXPECT_DOUBLE_EQ(c.max_range, 7.5);
  EXPECT_DOUBLE_EQ(c.max_abs_coordinate, 15.0);
  EXPECT_DOUBLE_EQ(c.max_age, 0.25);
}

TEST(PerceptionConfig, EmptyFileGivesTheDefaults) {
  const TempDir dir;
  EXPECT_DOUBLE_EQ(load_perception_config(dir.write("e.yaml", "")).filter.max_range,
                   DetectionFilterConfig{}.max_range);
}

struct BadCase {
  const char* name;
  const char* yaml;
  const char* key;
};

class PerceptionConfigBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(PerceptionConfigBad, NamesTheFileAndTheKey) {
  const TempDir dir;
  const std::string path = dir.write("bad.yaml", GetParam().yaml);
  try {
    load_perception_config(path);
    FAIL() << "accepted: " << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), GetParam().key) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PerceptionConfigBad,
    ::testing::Values(BadCase{"UnknownKey", "max_rnage: 3\n", "max_rnage"},
                      BadCase{"UnknownCameraKey", "camera:\n  z: 1\n", "camera.z"},
                      BadCase{"ConfidenceAboveOne", "min_confidence: 1.5\n", "min_confidence"},
                      BadCase{"NegativeMinRange", "min_range: -1\n", "min_range"},
                      BadCase{"MaxRangeBelowMinRange", "min_range: 3\nmax_range: 2\n", "max_range"},
                      BadCase{"MinRangeAboveDefaultMax", "min_range: 30\n", "min_range"},
                      BadCase{"ZeroMaxAge", "max_age: 0\n", "max_age"},
                      BadCase{"TextMaxAge", "max_age: soon\n", "max_age"},
                      BadCase{"YawOutOfRange", "camera:\n  yaw: 7\n", "camera.yaw"},
                      BadCase{"CameraNotAMap", "camera: 3\n", "camera"},
                      BadCase{"NanCoordinateBound", "max_abs_coordinate: .nan\n", "max_abs_coordinate"}),
    [](const ::testing::TestParamInfo<BadCase>& c) { return std::string(c.param.name); });

TEST(PerceptionConfig, MissingFileNamesTheFile) {
  try {
    load_perception_config("/nonexistent/perception.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/perception.yaml"));
  }
}

}  // namespace
}  // namespace ilm
