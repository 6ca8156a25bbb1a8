// The robot files (config/robot/*.yaml): the shipped ones load with their documented numbers, and
// a malformed file names the file, the dotted key and the reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ilm/config/robot_config.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

using ::testing::HasSubstr;

const std::string kRobots = std::string(ILM_SOURCE_DIR) + "/config/robot/";

TEST(RobotConfig, ShippedAdultSizeFile) {
  const RobotConfig r = load_robot_config(kRobots + "adultsize.yaml");
  EXPECT_EQ(r.name, "adultsize");
  EXPECT_NEAR(r.kinematics.neck_height(), 1.18, 1e-12);
  EXPECT_NEAR(camera::camera_pose_of(r.kinematics, {}, {}).z, 1.25, 1e-12);
  EXPECT_EQ(r.camera.model, camera::DistortionModel::PlumbBob);
  EXPECT_EQ(r.camera.width, 640);
  EXPECT_DOUBLE_EQ(r.camera.distortion[0], -0.10);
  EXPECT_DOUBLE_EQ(r.camera.distortion[3], -0.0003);
  EXPECT_NEAR(r.errors.imu_tilt_sigma, 0.5 * M_PI / 180.0, 1e-15);
  EXPECT_FALSE(camera::check_intrinsics(r.camera));
  const camera::ProjectionConfig p = r.projection();
  EXPECT_DOUBLE_EQ(p.max_range, 9.0);
  EXPECT_DOUBLE_EQ(p.pixel_sigma, 1.5);
  EXPECT_NEAR(p.pose_sigma.pitch, std::hypot(0.5, 0.3) * M_PI / 180.0, 1e-15);
}

TEST(RobotConfig, ShippedKidSizeFile) {
  const RobotConfig r = load_robot_config(kRobots + "kidsize.yaml");
  EXPECT_EQ(r.name, "kidsize");
  EXPECT_NEAR(camera::camera_pose_of(r.kinematics, {}, {}).z, 0.75, 1e-12);
  EXPECT_EQ(r.camera.model, camera::DistortionModel::Equidistant);
  EXPECT_DOUBLE_EQ(r.camera.distortion[0], 0.03);
  EXPECT_DOUBLE_EQ(r.camera.distortion[4], 0.0);
  EXPECT_DOUBLE_EQ(r.max_range, 6.0);
  EXPECT_NEAR(r.min_depression, 2.0 * M_PI / 180.0, 1e-15);
}

const std::string kMinimal =
    "kinematics:\n"
    "  torso_pivot_height: 0.5\n"
    "  neck_offset: {x: 0, y: 0, z: 0.4}\n"
    "  camera_offset: {x: 0.05, y: 0, z: 0.05}\n"
    "camera: {fx: 500, fy: 500, cx: 320, cy: 240, width: 640, height: 480}\n";

TEST(RobotConfig, MinimalFileGivesDefaultsForTheRest) {
  const TempDir dir;
  const RobotConfig r = load_robot_config(dir.write("r.yaml", kMinimal));
  EXPECT_EQ(r.camera.model, camera::DistortionModel::PlumbBob);
  EXPECT_DOUBLE_EQ(r.camera.distortion[0], 0.0);
  EXPECT_DOUBLE_EQ(r.errors.pixel_sigma, camera::SensorErrors{}.pixel_sigma);
  EXPECT_DOUBLE_EQ(r.kinematics.camera_mount_pitch, 0.0);
}

struct BadCase {
  const char* name;
  std::string yaml;
  const char* key;
  const char* reason;  ///< part of the message
};

class RobotConfigBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(RobotConfigBad, NamesTheFileTheKeyAndTheReason) {
  const TempDir dir;
  const std::string path = dir.write("bad.yaml", GetParam().yaml);
  try {
    load_robot_config(path);
    FAIL() << "accepted: " << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), GetParam().key) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.reason(), HasSubstr(GetParam().reason)) << e.what();
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RobotConfigBad,
    ::testing::Values(
        BadCase{"UnknownKey", kMinimal + "camra: 1\n", "camra", "unknown key"},
        BadCase{"MissingCamera",
                "kinematics: {torso_pivot_height: 0.5, neck_offset: {x: 0, y: 0, z: 0.4}, "
                "camera_offset: {x: 0, y: 0, z: 0}}\n",
                "camera", "missing"},
        BadCase{"MissingFx", replaced(kMinimal, "fx: 500, ", ""), "camera.fx", "missing"},
        BadCase{"ZeroFocalLength", replaced(kMinimal, "fx: 500", "fx: 0"), "camera.fx", "must be > 0"},
        BadCase{"PrincipalPointOutside", replaced(kMinimal, "cx: 320", "cx: 700"), "camera.cx",
                "inside the image"},
        BadCase{"UnknownModel", replaced(kMinimal, "height: 480", "height: 480, distortion_model: fish"),
                "camera.distortion_model", "unknown model"},
        BadCase{"DistortionNotNumbers",
                replaced(kMinimal, "height: 480", "height: 480, distortion: [a, 0, 0, 0, 0]"),
                "camera.distortion", "item 0"},
        BadCase{"NeckOffsetMissingAxis", replaced(kMinimal, "{x: 0, y: 0, z: 0.4}", "{x: 0, y: 0}"),
                "kinematics.neck_offset.z", "missing"},
        BadCase{"CameraOffsetInMillimetres",
                replaced(kMinimal, "{x: 0.05, y: 0, z: 0.05}", "{x: 50, y: 0, z: 50}"),
                "kinematics.camera_offset.x", "within"},
        BadCase{"NegativePivot", replaced(kMinimal, "torso_pivot_height: 0.5", "torso_pivot_height: -1"),
                "kinematics.torso_pivot_height", "> 0"},
        BadCase{"TiltSigmaTooLarge", kMinimal + "errors: {imu_tilt_sigma_deg: 45}\n",
                "errors.imu_tilt_sigma_deg", "degrees"},
        BadCase{"UnknownErrorKey", kMinimal + "errors: {imu_sigma: 1}\n", "errors.imu_sigma", "unknown key"},
        BadCase{"ZeroRange", kMinimal + "projection: {max_range: 0}\n", "projection.max_range", "> 0"}),
    [](const ::testing::TestParamInfo<BadCase>& c) { return std::string(c.param.name); });

TEST(RobotConfig, DistortionOfTheWrongLengthNamesTheModel) {
  const TempDir dir;
  const std::string path = dir.write(
      "r.yaml", replaced(kMinimal, "height: 480",
                         "height: 480, distortion_model: equidistant, distortion: [0, 0, 0, 0, 0]"));
  try {
    load_robot_config(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "camera.distortion");
    EXPECT_THAT(e.reason(), HasSubstr("expected 4 numbers, got 5"));
  }
}

TEST(RobotConfig, MissingFileNamesTheFile) {
  try {
    load_robot_config("/nonexistent/robot.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.yaml"));
  }
}

}  // namespace
}  // namespace ilm
