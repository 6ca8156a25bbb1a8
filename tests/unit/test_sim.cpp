// The simulation pieces: the camera's view and noise model (paper, "Simulation") and the robot
// trajectories (paper, "Simulation" and "Field Test").

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "ilm/sim/camera.hpp"
#include "ilm/sim/trajectory.hpp"
#include "test_helpers.hpp"

namespace ilm::sim {
namespace {

using test::make_rng;
using test::random_pose;

constexpr double kDegree = M_PI / 180.0;

/// The world point at `range` [m] and `bearing` [rad] from the robot.
Eigen::Vector2d point_at(const Pose2& T_world_body, double range, double bearing) {
  return T_world_body.transform({range * std::cos(bearing), range * std::sin(bearing)});
}

using test::adult_map;

TEST(Camera, VisibilityRespectsTheFieldOfView) {
  const CameraModel camera;  // 110 degrees
  for (const Pose2& robot : {Pose2{0.0, 0.0, 0.0}, Pose2{1.0, -2.0, 2.0}, Pose2{-3.0, 1.0, -M_PI}}) {
    for (double sign : {1.0, -1.0}) {
      EXPECT_TRUE(is_visible(camera, robot, point_at(robot, 3.0, sign * 54.0 * kDegree)));
      EXPECT_FALSE(is_visible(camera, robot, point_at(robot, 3.0, sign * 56.0 * kDegree)));
      EXPECT_FALSE(is_visible(camera, robot, point_at(robot, 3.0, sign * 170.0 * kDegree)));
    }
  }
}

TEST(Camera, VisibilityRespectsTheRangeLimits) {
  const CameraModel camera;  // 0.3 m to 7 m
  const Pose2 robot{2.0, 1.0, 0.8};
  EXPECT_TRUE(is_visible(camera, robot, point_at(robot, 6.9, 0.2)));
  EXPECT_FALSE(is_visible(camera, robot, point_at(robot, 7.1, 0.2)));
  EXPECT_TRUE(is_visible(camera, robot, point_at(robot, 0.4, -0.2)));
  EXPECT_FALSE(is_visible(camera, robot, point_at(robot, 0.2, -0.2)));
}

TEST(Camera, NoiselessFrameIsExactlyTheVisibleLandmarksInTheBodyFrame) {
  auto rng = make_rng();
  const CameraModel camera;
  const DetectionNoise none{0.0, 0.0, 0.0, 0.0};
  int total = 0;
  for (int i = 0; i < 200; ++i) {
    const Pose2 robot = random_pose(rng);
    std::set<int> visible, reported;
    for (const Landmark& l : adult_map().landmarks())
      if (is_visible(camera, robot, l.p_world)) visible.insert(l.id);
    for (const SimDetection& d : observe(adult_map(), robot, camera, none, rng)) {
      ASSERT_GE(d.true_landmark, 0);
      const Landmark& l = adult_map().landmarks()[d.true_landmark];
      EXPECT_TRUE(reported.insert(d.true_landmark).second) << "landmark reported twice";
      EXPECT_LE((robot.transform(d.observation.p_body) - l.p_world).norm(), 1e-12);
      EXPECT_EQ(d.observation.type, l.type);
      EXPECT_GT(d.observation.confidence, 0.0);
      EXPECT_LE(d.observation.confidence, 1.0);
      ++total;
    }
    EXPECT_EQ(reported, visible) << "pose " << i;
  }
  EXPECT_GT(total, 200);  // the check above saw real frames
}

TEST(Camera, PositionNoiseStaysWithinTheBoundPerCoordinate) {
  auto rng = make_rng();
  const CameraModel camera;
  DetectionNoise noise;
  noise.position_noise = 0.5;
  double largest = 0.0;
  for (int i = 0; i < 300; ++i) {
    const Pose2 robot = random_pose(rng);
    for (const SimDetection& d : observe(adult_map(), robot, camera, noise, rng)) {
      const Eigen::Vector2d truth = robot.inverse_transform(adult_map().landmarks()[d.true_landmark].p_world);
      const Eigen::Vector2d offset = d.observation.p_body - truth;
      EXPECT_LE(offset.cwiseAbs().maxCoeff(), 0.5 + 1e-12);
      largest = std::max(largest, offset.cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GT(largest, 0.45);  // the noise does use its whole range
}

TEST(Camera, MissRateOneReportsNoTrueDetections) {
  auto rng = make_rng();
  DetectionNoise noise;
  noise.miss_rate = 1.0;
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(observe(adult_map(), random_pose(rng), {}, noise, rng).empty());
  noise.false_positive_rate = 2.0;
  for (int i = 0; i < 100; ++i)
    for (const SimDetection& d : observe(adult_map(), random_pose(rng), {}, noise, rng))
      EXPECT_EQ(d.true_landmark, -1);
}

TEST(Camera, MisclassificationRateOneAlwaysChangesTheType) {
  auto rng = make_rng();
  DetectionNoise noise;
  noise.misclassification_rate = 1.0;
  int total = 0;
  for (int i = 0; i < 200; ++i)
    for (const SimDetection& d : observe(adult_map(), random_pose(rng), {}, noise, rng)) {
      EXPECT_TRUE(is_valid(d.observation.type));
      EXPECT_NE(d.observation.type, adult_map().landmarks()[d.true_landmark].type);
      ++total;
    }
  EXPECT_GT(total, 200);
}

TEST(Camera, FalsePositivesArePoissonWithTheGivenMeanAndInView) {
  auto rng = make_rng();
  const CameraModel camera;
  DetectionNoise noise;
  noise.false_positive_rate = 1.5;
  const Pose2 robot{-1.0, 0.5, 0.3};
  const int frames = 4000;
  int spurious = 0, frames_without = 0;
  for (int i = 0; i < frames; ++i) {
    int in_frame = 0;
    for (const SimDetection& d : observe(adult_map(), robot, camera, noise, rng)) {
      if (d.true_landmark >= 0) continue;
      ++in_frame;
      EXPECT_TRUE(is_visible(camera, Pose2{}, d.observation.p_body)) << d.observation.p_body.transpose();
    }
    spurious += in_frame;
    frames_without += in_frame == 0 ? 1 : 0;
  }
  // Mean 1.5 (standard error 0.019); P(no false positive) = exp(-1.5) = 0.223 (standard error 0.007).
  EXPECT_NEAR(static_cast<double>(spurious) / frames, 1.5, 0.08);
  EXPECT_NEAR(static_cast<double>(frames_without) / frames, std::exp(-1.5), 0.03);
}

TEST(Camera, SameSeedGivesIdenticalFrames) {
  const DetectionNoise noise{0.5, 0.1, 1.0, 0.1};
  std::mt19937 a(7), b(7), poses(3);
  for (int i = 0; i < 100; ++i) {
    const Pose2 robot = random_pose(poses);
    const auto frame_a = observe(adult_map(), robot, {}, noise, a),
               frame_b = observe(adult_map(), robot, {}, noise, b);
    ASSERT_EQ(frame_a.size(), frame_b.size());
    const auto observations = observations_of(frame_a);
    ASSERT_EQ(observations.size(), frame_a.size());
    for (std::size_t k = 0; k < frame_a.size(); ++k) {
      EXPECT_EQ(frame_a[k].true_landmark, frame_b[k].true_landmark);
      EXPECT_EQ(frame_a[k].observation.type, frame_b[k].observation.type);
      EXPECT_EQ(frame_a[k].observation.p_body, frame_b[k].observation.p_body);
      EXPECT_EQ(observations[k].p_body, frame_a[k].observation.p_body);
    }
  }
}

// ---- Trajectories, for every shape by its configuration name ----

class TrajectoryShapes : public ::testing::TestWithParam<std::string> {
 protected:
  TrajectoryShape shape() const { return trajectory_shape_from_string(GetParam()).value(); }
  Trajectory make(const FieldDimensions& field = FieldDimensions::adult_size(), bool enter = true) const {
    TrajectoryConfig config;
    config.enter_from_touch_line = enter;
    return Trajectory::make(shape(), field, config);
  }
};

TEST_P(TrajectoryShapes, NameRoundTrips) {
  ASSERT_TRUE(trajectory_shape_from_string(GetParam()).has_value());
  EXPECT_EQ(to_string(shape()), GetParam());
}

TEST_P(TrajectoryShapes, StaysInsideTheField) {
  for (const FieldDimensions& field : {FieldDimensions::adult_size(), FieldDimensions::kid_size()}) {
    const Trajectory trajectory = make(field);
    const double end = trajectory.entry_duration() + 2.0 * trajectory.lap_duration();
    for (double t = 0.0; t <= end; t += 0.05) {
      const Pose2 p = trajectory.at(t).pose;
      ASSERT_LE(std::abs(p.x), field.field_length / 2.0 + 1e-9) << "t = " << t;
      ASSERT_LE(std::abs(p.y), field.field_width / 2.0 + 1e-9) << "t = " << t;
    }
  }
}

TEST_P(TrajectoryShapes, IsContinuousAndReachesEveryWaypoint) {
  const TrajectoryConfig config;
  const Trajectory trajectory = make();
  const double dt = 0.01, end = trajectory.entry_duration() + 1.5 * trajectory.lap_duration();
  std::vector<double> closest(trajectory.waypoints().size(), 1e9);
  Pose2 previous = trajectory.at(0.0).pose;
  for (int k = 1; k * dt <= end; ++k) {
    const Pose2 p = trajectory.at(k * dt).pose;
    ASSERT_LE(position_distance(p, previous), config.speed * dt + 1e-9) << "t = " << k * dt;
    ASSERT_LE(heading_distance(p, previous), config.turn_rate * dt + 1e-9) << "t = " << k * dt;
    for (std::size_t w = 0; w < closest.size(); ++w)
      closest[w] = std::min(closest[w], (p.translation() - trajectory.waypoints()[w]).norm());
    previous = p;
  }
  for (std::size_t w = 0; w < closest.size(); ++w)
    EXPECT_LE(closest[w], config.speed * dt) << "waypoint " << w;
}

TEST_P(TrajectoryShapes, IntegratingTheTrueVelocitiesReproducesThePose) {
  const Trajectory trajectory = make();
  const double h = 1e-4, end = trajectory.entry_duration() + trajectory.lap_duration();
  Pose2 integrated = trajectory.at(0.0).pose;
  for (int k = 0; (k + 1) * h <= end; ++k) {
    const Odometry u = trajectory.at((k + 0.5) * h).velocity;  // midpoint rule
    const Eigen::Vector2d step = integrated.rotation() * Eigen::Vector2d(u.v_forward, u.v_side) * h;
    integrated = {integrated.x + step.x(), integrated.y + step.y(),
                  wrap_angle(integrated.theta + u.yaw_rate * h)};
    if ((k + 1) % 10000 == 0 || (k + 2) * h > end) {
      ASSERT_POSE_NEAR(integrated, trajectory.at((k + 1) * h).pose, 2e-3, 2e-3) << "t = " << (k + 1) * h;
    }
  }
}

TEST_P(TrajectoryShapes, EntersFromTheOwnTouchLineFacingTheField) {
  for (const FieldDimensions& field : {FieldDimensions::adult_size(), FieldDimensions::kid_size()}) {
    const Trajectory trajectory = make(field);
    const Pose2 start = trajectory.at(0.0).pose;
    EXPECT_LT(start.x, 0.0);
    EXPECT_NEAR(std::abs(start.y), field.field_width / 2.0, 1e-9);
    EXPECT_GT(-std::copysign(1.0, start.y) * std::sin(start.theta), 0.0) << "heading " << start.theta;
    EXPECT_GT(trajectory.entry_duration(), 0.0);
    EXPECT_LE(
        (trajectory.at(trajectory.entry_duration()).pose.translation() - trajectory.waypoints()[0]).norm(),
        1e-9);
  }
}

TEST(Trajectory, EntryXFractionPlacesTheStartOnTheTouchLine) {
  const FieldDimensions field = FieldDimensions::adult_size();
  for (const double fraction : {0.0, 0.25, 0.5, 0.7, 1.0}) {
    TrajectoryConfig config;
    config.entry_x_fraction = fraction;
    const Pose2 start = Trajectory::make(TrajectoryShape::X, field, config).at(0.0).pose;
    EXPECT_NEAR(start.x, -fraction * field.field_length / 2.0, 1e-12) << fraction;
    EXPECT_NEAR(std::abs(start.y), field.field_width / 2.0, 1e-12) << fraction;
  }
}

TEST_P(TrajectoryShapes, WithoutEntryStartsAtTheFirstWaypoint) {
  const Trajectory trajectory = make(FieldDimensions::adult_size(), false);
  EXPECT_EQ(trajectory.entry_duration(), 0.0);
  const Eigen::Vector2d leg = trajectory.waypoints()[1] - trajectory.waypoints()[0];
  EXPECT_POSE_NEAR(
      trajectory.at(0.0).pose,
      (Pose2{trajectory.waypoints()[0].x(), trajectory.waypoints()[0].y(), std::atan2(leg.y(), leg.x())}),
      1e-9, 1e-9);
}

TEST_P(TrajectoryShapes, LapsRepeat) {
  const Trajectory trajectory = make();
  ASSERT_GT(trajectory.lap_duration(), 0.0);
  for (double fraction : {0.0, 0.13, 0.5, 0.77, 0.999}) {
    const double t = trajectory.entry_duration() + fraction * trajectory.lap_duration();
    for (int lap = 1; lap <= 3; ++lap)
      EXPECT_POSE_NEAR(trajectory.at(t + lap * trajectory.lap_duration()).pose, trajectory.at(t).pose, 1e-6,
                       1e-6)
          << "fraction " << fraction << ", lap " << lap;
  }
}

INSTANTIATE_TEST_SUITE_P(AllShapes, TrajectoryShapes,
                         ::testing::Values("rectangle", "c", "x", "zigzag", "random_walk"),
                         [](const auto& test_info) { return test_info.param; });

TEST(Trajectory, RectangleGoesThroughTheFourGoalAreaCorners) {
  const auto sorted = [](std::vector<Eigen::Vector2d> points) {
    std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    return points;
  };
  const auto adult =
      Trajectory::make(TrajectoryShape::Rectangle, FieldDimensions::adult_size(), {}).waypoints();
  const auto kid = Trajectory::make(TrajectoryShape::Rectangle, FieldDimensions::kid_size(), {}).waypoints();
  EXPECT_EQ(sorted(adult), sorted({{-6.0, -2.0}, {-6.0, 2.0}, {6.0, -2.0}, {6.0, 2.0}}));
  EXPECT_EQ(sorted(kid), sorted({{-3.5, -1.5}, {-3.5, 1.5}, {3.5, -1.5}, {3.5, 1.5}}));
}

TEST(Trajectory, RandomWalkDependsOnlyOnTheSeed) {
  TrajectoryConfig config;
  const auto walk = [&](unsigned seed) {
    config.seed = seed;
    return Trajectory::make(TrajectoryShape::RandomWalk, FieldDimensions::adult_size(), config).waypoints();
  };
  EXPECT_EQ(walk(5), walk(5));
  EXPECT_NE(walk(5), walk(6));
  EXPECT_FALSE(trajectory_shape_from_string("circle").has_value());
}

}  // namespace
}  // namespace ilm::sim
