// The simulator's settings (config/services/sim.yaml): the shipped file states the defaults, which
// are the sim library's (the paper's simulation); every key is applied; bad values name the file
// and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "ilm/config/sim_config.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

using ::testing::HasSubstr;

const std::string kShipped = std::string(ILM_SOURCE_DIR) + "/config/services/sim.yaml";

void expect_same(const SimConfig& a, const SimConfig& b) {
  EXPECT_EQ(a.robot_id, b.robot_id);
  EXPECT_EQ(a.field, b.field);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_DOUBLE_EQ(a.speed, b.speed);
  EXPECT_DOUBLE_EQ(a.turn_rate, b.turn_rate);
  EXPECT_DOUBLE_EQ(a.standing_time, b.standing_time);
  EXPECT_DOUBLE_EQ(a.start_x_fraction, b.start_x_fraction);
  EXPECT_DOUBLE_EQ(a.laps, b.laps);
  EXPECT_DOUBLE_EQ(a.duration, b.duration);
  EXPECT_DOUBLE_EQ(a.frame_rate, b.frame_rate);
  EXPECT_DOUBLE_EQ(a.odometry_rate, b.odometry_rate);
  EXPECT_DOUBLE_EQ(a.odometry_noise, b.odometry_noise);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_DOUBLE_EQ(a.noise, b.noise);
  EXPECT_DOUBLE_EQ(a.misclassification, b.misclassification);
  EXPECT_DOUBLE_EQ(a.false_positives, b.false_positives);
  EXPECT_DOUBLE_EQ(a.miss_rate, b.miss_rate);
  EXPECT_DOUBLE_EQ(a.range, b.range);
  EXPECT_DOUBLE_EQ(a.min_range, b.min_range);
  EXPECT_DOUBLE_EQ(a.fov, b.fov);
  EXPECT_EQ(a.camera_mode, b.camera_mode);
  EXPECT_EQ(a.robot, b.robot);
  EXPECT_DOUBLE_EQ(a.head_yaw_amplitude, b.head_yaw_amplitude);
  EXPECT_DOUBLE_EQ(a.head_scan_frequency, b.head_scan_frequency);
  EXPECT_DOUBLE_EQ(a.gait_frequency, b.gait_frequency);
  EXPECT_DOUBLE_EQ(a.sway_roll, b.sway_roll);
  EXPECT_DOUBLE_EQ(a.sway_pitch, b.sway_pitch);
  EXPECT_DOUBLE_EQ(a.tilt_error_time, b.tilt_error_time);
}

TEST(SimConfig, ShippedFileStatesTheDefaults) {
  expect_same(load_sim_config(kShipped), SimConfig{});
}

TEST(SimConfig, ShippedFileDocumentsEveryKey) {
  std::ifstream file(kShipped);
  std::stringstream text;
  text << file.rdbuf();
  for (const char* key : {"robot_id",
                          "field",
                          "shape",
                          "speed",
                          "turn_rate",
                          "standing_time",
                          "start_x_fraction",
                          "laps",
                          "duration",
                          "frame_rate",
                          "odometry_rate",
                          "odometry_noise",
                          "seed",
                          "noise",
                          "misclassification",
                          "false_positives",
                          "miss_rate",
                          "range",
                          "min_range",
                          "fov",
                          "camera_mode",
                          "robot",
                          "head_yaw_amplitude",
                          "head_scan_frequency",
                          "gait_frequency",
                          "sway_roll",
                          "sway_pitch",
                          "tilt_error_time",
                          "game_script"}) {
    // Set, or shown commented out, at the start of a line.
    EXPECT_TRUE(std::regex_search(text.str(), std::regex(std::string("(^|\n)(# )?") + key + ":")))
        << key << " is not in " << kShipped;
  }
}

TEST(SimConfig, DefaultsAreTheSimLibrarysAndThePapers) {
  const SimConfig c;
  const sim::CameraModel camera;
  const sim::DetectionNoise noise;
  const sim::TrajectoryConfig trajectory;
  const sim::OdometryNoise odometry;
  EXPECT_NEAR(c.fov * M_PI / 180.0, camera.fov_rad, 1e-12);
  EXPECT_DOUBLE_EQ(c.range, camera.max_range);
  EXPECT_DOUBLE_EQ(c.min_range, camera.min_range);
  EXPECT_DOUBLE_EQ(c.noise, noise.position_noise);
  EXPECT_DOUBLE_EQ(c.misclassification, noise.misclassification_rate);
  EXPECT_DOUBLE_EQ(c.false_positives, noise.false_positive_rate);
  EXPECT_DOUBLE_EQ(c.miss_rate, noise.miss_rate);
  EXPECT_DOUBLE_EQ(c.speed, trajectory.speed);
  EXPECT_DOUBLE_EQ(c.turn_rate, trajectory.turn_rate);
  EXPECT_DOUBLE_EQ(c.standing_time, trajectory.standing_time);
  EXPECT_DOUBLE_EQ(c.start_x_fraction, trajectory.entry_x_fraction);
  EXPECT_DOUBLE_EQ(c.odometry_noise, odometry.increment);
  EXPECT_DOUBLE_EQ(c.fov, 110.0);
  EXPECT_DOUBLE_EQ(c.noise, 0.5);
  EXPECT_DOUBLE_EQ(c.frame_rate, 20.0);
  EXPECT_DOUBLE_EQ(c.odometry_rate, 100.0);
}

TEST(SimConfig, EveryShapeIsATrajectoryOfTheSimLibrary) {
  for (const std::string& shape : sim_trajectory_shapes()) {
    const auto parsed = sim::trajectory_shape_from_string(shape);
    ASSERT_TRUE(parsed.has_value()) << shape;
    EXPECT_EQ(sim::to_string(*parsed), shape);
  }
  EXPECT_EQ(sim_trajectory_shapes().size(), 5u);
}

TEST(SimConfig, EmptyFileGivesTheDefaults) {
  const TempDir dir;
  expect_same(load_sim_config(dir.write("empty.yaml", "")), SimConfig{});
}

TEST(SimConfig, EveryKeyIsApplied) {
  const TempDir dir;
  const SimConfig c = load_sim_config(
      dir.write("s.yaml",
                "robot_id: robot3\nfield: fields/venue.yaml\nshape: zigzag\nspeed: 0.8\nturn_rate: 2\n"
                "standing_time: 0\nlaps: 1.5\nduration: 30\nframe_rate: 30\nodometry_rate: 50\n"
                "odometry_noise: 0\nseed: 4294967295\nnoise: 0.1\nmisclassification: 0.2\n"
                "false_positives: 1.5\nmiss_rate: 0.3\nrange: 5\nmin_range: 0.5\nfov: 90\n"));
  EXPECT_EQ(c.robot_id, "robot3");
  EXPECT_EQ(c.field, dir.path("fields/venue.yaml"));  // relative to the sim file
  EXPECT_EQ(c.shape, "zigzag");
  EXPECT_DOUBLE_EQ(c.speed, 0.8);
  EXPECT_DOUBLE_EQ(c.turn_rate, 2.0);
  EXPECT_DOUBLE_EQ(c.standing_time, 0.0);
  EXPECT_DOUBLE_EQ(c.laps, 1.5);
  EXPECT_DOUBLE_EQ(c.duration, 30.0);
  EXPECT_DOUBLE_EQ(c.frame_rate, 30.0);
  EXPECT_DOUBLE_EQ(c.odometry_rate, 50.0);
  EXPECT_DOUBLE_EQ(c.odometry_noise, 0.0);
  EXPECT_EQ(c.seed, 4294967295u);
  EXPECT_DOUBLE_EQ(c.noise, 0.1);
  EXPECT_DOUBLE_EQ(c.misclassification, 0.2);
  EXPECT_DOUBLE_EQ(c.false_positives, 1.5);
  EXPECT_DOUBLE_EQ(c.miss_rate, 0.3);
  EXPECT_DOUBLE_EQ(c.range, 5.0);
  EXPECT_DOUBLE_EQ(c.min_range, 0.5);
  EXPECT_DOUBLE_EQ(c.fov, 90.0);
}

TEST(SimConfig, CameraKeysAreApplied) {
  const TempDir dir;
  const SimConfig c = load_sim_config(dir.write(
      "s.yaml",
      "camera_mode: true\nrobot: robots/kid.yaml\nhead_yaw_amplitude: 45\nhead_scan_frequency: 0.5\n"
      "gait_frequency: 2\nsway_roll: 3\nsway_pitch: 2\ntilt_error_time: 1\n"));
  EXPECT_TRUE(c.camera_mode);
  EXPECT_EQ(c.robot, dir.path("robots/kid.yaml"));  // relative to the sim file
  EXPECT_DOUBLE_EQ(c.head_yaw_amplitude, 45.0);
  EXPECT_DOUBLE_EQ(c.head_scan_frequency, 0.5);
  EXPECT_DOUBLE_EQ(c.gait_frequency, 2.0);
  EXPECT_DOUBLE_EQ(c.sway_roll, 3.0);
  EXPECT_DOUBLE_EQ(c.sway_pitch, 2.0);
  EXPECT_DOUBLE_EQ(c.tilt_error_time, 1.0);
}

TEST(SimConfig, AbsoluteFieldPathIsKept) {
  const TempDir dir;
  EXPECT_EQ(load_sim_config(dir.write("s.yaml", "field: /opt/fields/a.yaml\n")).field, "/opt/fields/a.yaml");
}

TEST(SimConfig, ValidateNamesTheOriginAndTheKey) {
  SimConfig c;
  c.frame_rate = 0.0;
  try {
    validate_sim_config(c, "command line");
    FAIL() << "a zero frame rate was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "command line");
    EXPECT_EQ(e.key(), "frame_rate");
  }
  EXPECT_NO_THROW(validate_sim_config(SimConfig{}, "defaults"));
}

struct BadSim {
  const char* name;
  const char* yaml;
  const char* key;
  const char* reason;  ///< a part of the message
};

class SimConfigErrors : public ::testing::TestWithParam<BadSim> {};

TEST_P(SimConfigErrors, NameTheFileAndTheKey) {
  const TempDir dir;
  const std::string path = dir.write("bad.yaml", GetParam().yaml);
  try {
    load_sim_config(path);
    FAIL() << "accepted " << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), GetParam().key);
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr(std::string("'") + GetParam().key + "'"));
    EXPECT_THAT(e.what(), HasSubstr(GetParam().reason));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, SimConfigErrors,
    ::testing::Values(
        BadSim{"UnknownKey", "framerate: 20\n", "framerate", "did you mean 'frame_rate'"},
        BadSim{"NotANumber", "frame_rate: fast\n", "frame_rate", "expected a number"},
        BadSim{"QuotedNumber", "speed: '0.5'\n", "speed", "expected a number"},
        BadSim{"ZeroFrameRate", "frame_rate: 0\n", "frame_rate", "in (0, 1000]"},
        BadSim{"HugeOdometryRate", "odometry_rate: 5000\n", "odometry_rate", "in (0, 1000]"},
        BadSim{"NegativeSpeed", "speed: -0.5\n", "speed", "> 0"},
        BadSim{"NegativeNoise", "noise: -0.1\n", "noise", ">= 0"},
        BadSim{"RateAboveOne", "misclassification: 1.5\n", "misclassification", "in [0, 1]"},
        BadSim{"MissRateAboveOne", "miss_rate: 2\n", "miss_rate", "in [0, 1]"},
        BadSim{"TooManyFalsePositives", "false_positives: 100\n", "false_positives", "in [0, 64]"},
        BadSim{"WideFov", "fov: 400\n", "fov", "in (0, 360]"},
        BadSim{"RangeBelowMinRange", "range: 0.2\n", "range", "> min_range"},
        BadSim{"MinRangeBeyondDefaultRange", "min_range: 8\n", "min_range", "below range"},
        BadSim{"UnknownShape", "shape: circle\n", "shape",
               "expected one of rectangle, c, x, zigzag, random_walk"},
        BadSim{"NegativeSeed", "seed: -1\n", "seed", "must be in [0, 4294967295]"},
        BadSim{"FractionalSeed", "seed: 1.5\n", "seed", "expected an integer"},
        BadSim{"EmptyRobotId", "robot_id: ''\n", "robot_id", "expected a non-empty string"},
        BadSim{"LongRobotId", "robot_id: a_robot_id_that_is_longer_than_32_chars\n", "robot_id", "1 to 32"},
        BadSim{"NegativeDuration", "duration: -1\n", "duration", ">= 0"},
        BadSim{"ListForANumber", "laps: [1, 2]\n", "laps", "got a list"},
        BadSim{"DuplicateKey", "seed: 1\nseed: 2\n", "seed", "duplicate key"},
        BadSim{"CameraModeWithoutRobot", "camera_mode: true\n", "camera_mode", "needs a robot file"},
        BadSim{"CameraModeNotABoolean", "camera_mode: maybe\n", "camera_mode", "expected true or false"},
        BadSim{"WideHeadSweep", "head_yaw_amplitude: 150\n", "head_yaw_amplitude", "in [0, 120]"},
        BadSim{"ZeroTiltErrorTime", "tilt_error_time: 0\n", "tilt_error_time", "> 0"}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(SimConfigErrors, MissingAndMalformedFilesNameTheFile) {
  const TempDir dir;
  try {
    load_sim_config(dir.path("none.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), dir.path("none.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("file not found"));
  }
  const std::string malformed = dir.write("m.yaml", "speed: [1, 2\n");
  try {
    load_sim_config(malformed);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), malformed);
    EXPECT_THAT(e.what(), HasSubstr("malformed YAML"));
  }
  try {
    load_sim_config(dir.write("list.yaml", "- 1\n- 2\n"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected a map"));
  }
}

}  // namespace
}  // namespace ilm
