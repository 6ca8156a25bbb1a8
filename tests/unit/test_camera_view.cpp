// The simulator's camera mode (ilm/sim/camera_view.hpp): pixels rendered through the camera model
// project back onto the true landmarks, the image decides visibility, the head scans and the torso
// sways as configured, the reported angles carry the robot file's errors, and a seed gives the
// same frames.
#include <gtest/gtest.h>

#include <cmath>

#include "ilm/camera/camera_frame.hpp"
#include "ilm/config/robot_config.hpp"
#include "ilm/config/sim_config.hpp"
#include "ilm/sim/camera_view.hpp"
#include "ilm/sim/simulated_robot.hpp"

namespace ilm::sim {
namespace {

const std::string kAdultSize = std::string(ILM_SOURCE_DIR) + "/config/robot/adultsize.yaml";

CameraViewConfig adult_view(bool with_errors) {
  SimConfig sim;
  sim.camera_mode = true;
  sim.robot = kAdultSize;
  CameraViewConfig c = camera_view_of(sim);
  if (!with_errors) c.errors = {0.0, 0.0, 0.0, 0.0};
  return c;
}

const FieldMap& adult_map() {
  static const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  return map;
}

TEST(CameraView, NoiselessPixelsProjectBackOntoTheTrueLandmarks) {
  const CameraViewConfig config = adult_view(false);
  CameraView view(config, 3);
  std::mt19937 rng(1);
  camera::ProjectionConfig projection;
  projection.max_range = 20.0;
  camera::FrameProjector projector(projection,
                                   camera::RobotDescription{config.kinematics, config.intrinsics});
  const Pose2 pose{-2.0, 1.0, 0.3};
  int checked = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = 0.05 * k;
    const CameraSimFrame f = view.observe(adult_map(), pose, t, true, DetectionNoise{}, rng);
    std::vector<Observation> observations;
    ASSERT_FALSE(projector.project(f.reported, observations));
    ASSERT_EQ(observations.size(), f.true_landmark.size());  // every rendered pixel gives a point
    for (std::size_t i = 0; i < observations.size(); ++i) {
      const Eigen::Vector2d truth =
          pose.inverse_transform(adult_map().landmarks()[f.true_landmark[i]].p_world);
      EXPECT_LT((observations[i].p_body - truth).norm(), 1e-6);
      EXPECT_EQ(observations[i].type, adult_map().landmarks()[f.true_landmark[i]].type);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(CameraView, TheImageDecidesWhatIsSeen) {
  const CameraViewConfig config = adult_view(true);
  CameraView view(config, 4);
  std::mt19937 rng(2);
  const Pose2 pose{0.0, 0.0, 0.0};
  for (int k = 0; k < 200; ++k) {
    const double t = 0.05 * k;
    const CameraSimFrame f = view.observe(adult_map(), pose, t, false, DetectionNoise{}, rng);
    const camera::CameraPose camera_pose =
        camera::camera_pose_of(config.kinematics, f.truth.head, f.truth.torso);
    for (std::size_t i = 0; i < f.reported.pixels.size(); ++i) {
      EXPECT_TRUE(config.intrinsics.contains(f.reported.pixels[i].pixel));
      const Eigen::Vector2d p = adult_map().landmarks()[f.true_landmark[i]].p_world;
      // In front of the camera: within 90 degrees of where it looks.
      const Eigen::Vector2d to_landmark = p - Eigen::Vector2d(camera_pose.x, camera_pose.y);
      EXPECT_GT(to_landmark.dot(Eigen::Vector2d(std::cos(camera_pose.yaw), std::sin(camera_pose.yaw))), 0.0);
      EXPECT_LE(p.norm(), config.max_range);
    }
    // Every landmark the camera images is reported (no misses configured).
    int in_view = 0;
    for (const Landmark& l : adult_map().landmarks())
      if (l.p_world.norm() <= config.max_range &&
          camera::project_to_pixel(config.intrinsics, camera_pose, {l.p_world.x(), l.p_world.y(), 0.0}))
        ++in_view;
    EXPECT_NEAR(static_cast<double>(f.reported.pixels.size()), in_view,
                1.0);  // noise may push one off the edge
  }
}

TEST(CameraView, HeadScansAndTorsoSwaysOnlyWhileWalking) {
  const CameraViewConfig config = adult_view(false);
  double max_yaw = 0.0, min_pitch = 10.0, max_pitch = -10.0;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.01 * k;  // one sweep period at 0.25 Hz
    const HeadTorso standing = true_head_torso(config, t, false);
    EXPECT_EQ(standing.torso.roll, 0.0);
    EXPECT_EQ(standing.torso.pitch, 0.0);
    const HeadTorso walking = true_head_torso(config, t, true);
    EXPECT_LE(std::abs(walking.torso.roll), config.sway.roll_amplitude + 1e-12);
    EXPECT_LE(std::abs(walking.torso.pitch), config.sway.pitch_amplitude + 1e-12);
    max_yaw = std::max(max_yaw, std::abs(walking.head.yaw));
    min_pitch = std::min(min_pitch, walking.head.pitch);
    max_pitch = std::max(max_pitch, walking.head.pitch);
  }
  EXPECT_NEAR(max_yaw, 60.0 * M_PI / 180.0, 1e-3);
  // Pitch follows the distance of interest: 5 m ahead at the centre, 1.5 m at the ends, from 1.25 m up.
  EXPECT_NEAR(min_pitch, std::atan2(1.25, 5.0), 1e-3);
  EXPECT_NEAR(max_pitch, std::atan2(1.25, 1.5), 1e-3);
  EXPECT_GT(std::abs(true_head_torso(config, 0.1, true).torso.roll), 0.0);
}

TEST(CameraView, ReportedAnglesCarryTheSensorErrors) {
  const CameraViewConfig config = adult_view(true);
  CameraView view(config, 5);
  std::mt19937 rng(3);
  double yaw_sq = 0.0, pitch_sq = 0.0, tilt_sq = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const CameraSimFrame f = view.observe(adult_map(), {}, 0.05 * k, true, DetectionNoise{}, rng);
    yaw_sq += std::pow(f.reported.head.yaw - f.truth.head.yaw, 2);
    pitch_sq += std::pow(f.reported.head.pitch - f.truth.head.pitch, 2);
    tilt_sq += std::pow(f.reported.torso.roll - f.truth.torso.roll, 2);
  }
  EXPECT_NEAR(std::sqrt(yaw_sq / n), config.errors.head_yaw_sigma, 0.03 * config.errors.head_yaw_sigma);
  EXPECT_NEAR(std::sqrt(pitch_sq / n), config.errors.head_pitch_sigma, 0.03 * config.errors.head_pitch_sigma);
  // The tilt error is correlated over 2 s (1000 s of frames: about 250 independent values).
  EXPECT_NEAR(std::sqrt(tilt_sq / n), config.errors.imu_tilt_sigma, 0.2 * config.errors.imu_tilt_sigma);
}

TEST(CameraView, SimulatedRobotInCameraModeIsDeterministic) {
  SimConfig sim;
  sim.camera_mode = true;
  sim.robot = kAdultSize;
  sim.duration = 5.0;
  sim.false_positives = 1.0;
  sim.misclassification = 0.1;
  sim.miss_rate = 0.1;
  validate_sim_config(sim, "test");
  SimulatedRobot a(adult_map(), sim), b(adult_map(), sim);
  int frames = 0, pixels = 0;
  while (!a.finished()) {
    const SimulatedInstant x = a.next(), y = b.next();
    ASSERT_EQ(x.camera_frame.has_value(), y.camera_frame.has_value());
    EXPECT_FALSE(x.frame);  // camera mode: no body-frame detections
    if (!x.camera_frame) continue;
    ++frames;
    ASSERT_EQ(x.camera_frame->reported.pixels.size(), y.camera_frame->reported.pixels.size());
    for (std::size_t i = 0; i < x.camera_frame->reported.pixels.size(); ++i) {
      EXPECT_EQ(x.camera_frame->reported.pixels[i].pixel, y.camera_frame->reported.pixels[i].pixel);
      ++pixels;
    }
    EXPECT_EQ(x.camera_frame->reported.head.yaw, y.camera_frame->reported.head.yaw);
  }
  EXPECT_EQ(frames, 100);
  EXPECT_GT(pixels, 100);
}

TEST(CameraView, CameraModeWithoutRobotFileIsRefused) {
  SimConfig sim;
  sim.camera_mode = true;
  try {
    validate_sim_config(sim, "sim.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "robot");
  }
}

}  // namespace
}  // namespace ilm::sim
