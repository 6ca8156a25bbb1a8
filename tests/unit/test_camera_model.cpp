// The camera model of the perception adapter (ilm/camera): pixel -> ground point against OpenCV's
// own forward model, refusals by reason, the camera chain, and the propagated covariance against a
// Monte-Carlo estimate.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <random>

#include "ilm/camera/camera_pose.hpp"
#include "ilm/camera/ground_projection.hpp"
#include "ilm/camera/intrinsics.hpp"

namespace ilm::camera {
namespace {

Intrinsics plumb_bob_camera() {
  Intrinsics c;
  c.fx = 610.0, c.fy = 605.0, c.cx = 322.0, c.cy = 238.0, c.width = 640, c.height = 480;
  c.model = DistortionModel::PlumbBob;
  c.distortion = {-0.12, 0.05, 0.0012, -0.0008, -0.01};
  return c;
}

Intrinsics fisheye_camera() {
  Intrinsics c;
  c.fx = 290.0, c.fy = 290.0, c.cx = 400.0, c.cy = 300.0, c.width = 800, c.height = 600;
  c.model = DistortionModel::Equidistant;
  c.distortion = {0.02, -0.01, 0.004, -0.001, 0.0};
  return c;
}

/// OpenCV's projection of body-frame points from a camera at `pose`, computed here from the pose
/// (rvec, tvec of the body -> optical transform), independently of the library.
std::vector<cv::Point2d> opencv_project(const Intrinsics& c, const CameraPose& pose,
                                        const std::vector<Eigen::Vector3d>& p_body) {
  const Eigen::Matrix3d r_optical_body =
      (rotation_rpy(pose.roll, pose.pitch, pose.yaw) * link_from_optical()).transpose();
  const Eigen::Vector3d t = -r_optical_body * pose.position();
  cv::Matx33d r_cv;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r_cv(i, j) = r_optical_body(i, j);
  cv::Vec3d rvec;
  cv::Rodrigues(r_cv, rvec);
  const cv::Vec3d tvec(t.x(), t.y(), t.z());
  std::vector<cv::Point3d> object;
  for (const auto& p : p_body) object.emplace_back(p.x(), p.y(), p.z());
  const cv::Matx33d k(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  std::vector<cv::Point2d> image;
  if (c.model == DistortionModel::Equidistant) {
    const cv::Vec4d d(c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]);
    cv::fisheye::projectPoints(object, image, rvec, tvec, k, d);
  } else {
    const std::vector<double> d(c.distortion.begin(), c.distortion.end());
    cv::projectPoints(object, rvec, tvec, k, d, image);
  }
  return image;
}

/// Poses a humanoid's camera takes: heights of a KidSize to an AdultSize head, looking down a
/// little to a lot, panned, rolled by the gait, off the body origin.
std::vector<CameraPose> camera_poses(int count) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> height(0.4, 1.3), pitch(0.15, 1.0), yaw(-1.2, 1.2), roll(-0.1, 0.1),
      offset(-0.1, 0.1);
  std::vector<CameraPose> out;
  for (int i = 0; i < count; ++i)
    out.push_back({offset(rng), offset(rng), height(rng), roll(rng), pitch(rng), yaw(rng)});
  return out;
}

/// Projects a grid of ground points with OpenCV, back with the library; returns how many points
/// were checked (inside the image, within range) and fails on any error above 1e-6 m.
int round_trip(const Intrinsics& c, const CameraPose& pose, double max_range) {
  std::vector<Eigen::Vector3d> ground;
  for (double x = -9.0; x <= 9.0; x += 0.25)
    for (double y = -9.0; y <= 9.0; y += 0.25) ground.emplace_back(x, y, 0.0);
  const std::vector<cv::Point2d> image = opencv_project(c, pose, ground);
  ProjectionConfig config;
  config.max_range = max_range;
  const GroundProjector projector(c, config);
  const Eigen::Matrix3d r_optical_body =
      (rotation_rpy(pose.roll, pose.pitch, pose.yaw) * link_from_optical()).transpose();
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector2d> expected;
  for (std::size_t i = 0; i < ground.size(); ++i) {
    const Eigen::Vector3d p_optical = r_optical_body * (ground[i] - pose.position());
    const Eigen::Vector2d pixel(image[i].x, image[i].y);
    // In front of the camera, inside the image, within range: what a camera would report.
    if (p_optical.z() <= 0.1 || !c.contains(pixel) || ground[i].head<2>().norm() > max_range) continue;
    // A plumb-bob polynomial folds back far outside the lens's field of view and maps such points
    // into the image too; no lens sees them, so they are no test of the inverse.
    if (c.model == DistortionModel::PlumbBob && (p_optical.head<2>() / p_optical.z()).norm() > 1.2) continue;
    // Far past the horizon margin only (a point a hair under it is refused by design).
    const Eigen::Vector3d ray = ground[i] - pose.position();
    if (-ray.z() < std::sin(2.0 * config.min_depression) * ray.norm()) continue;
    pixels.push_back(pixel);
    expected.push_back(ground[i].head<2>());
  }
  std::vector<Projection> back;
  projector.project(pose, pixels, back);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    EXPECT_TRUE(back[i].point) << "pixel " << pixels[i].transpose()
                               << " refused: " << to_string(back[i].refusal);
    if (!back[i].point) continue;
    EXPECT_LT((back[i].point->p_body - expected[i]).norm(), 1e-6)
        << "pixel " << pixels[i].transpose() << " ground " << expected[i].transpose();
  }
  return static_cast<int>(pixels.size());
}

TEST(CameraModel, DistortMatchesOpenCv) {
  for (const Intrinsics& c : {plumb_bob_camera(), fisheye_camera()}) {
    const CameraPose straight{0, 0, 0, 0, 0, 0};
    for (double a = -0.6; a <= 0.6; a += 0.1)
      for (double b = -0.45; b <= 0.45; b += 0.15) {
        const Eigen::Vector3d p_body(1.0, -a, -b);  // optical (a, b, 1)
        const auto image = opencv_project(c, straight, {p_body});
        const Eigen::Vector2d ours = to_pixel(c, Eigen::Vector2d(a, b));
        EXPECT_NEAR(ours.x(), image[0].x, 1e-9);
        EXPECT_NEAR(ours.y(), image[0].y, 1e-9);
      }
  }
}

TEST(CameraModel, PlumbBobRoundTripRecoversGroundPointsToAMicrometre) {
  int checked = 0;
  for (const CameraPose& pose : camera_poses(40)) checked += round_trip(plumb_bob_camera(), pose, 12.0);
  EXPECT_GT(checked, 15000);  // the whole image at many poses, not a handful of points
}

TEST(CameraModel, FisheyeRoundTripRecoversGroundPointsToAMicrometre) {
  int checked = 0;
  for (const CameraPose& pose : camera_poses(40)) checked += round_trip(fisheye_camera(), pose, 12.0);
  EXPECT_GT(checked, 15000);
}

TEST(CameraModel, PositivePitchLooksDown) {
  Intrinsics c = plumb_bob_camera();
  c.distortion = {};
  const GroundProjector projector(c, ProjectionConfig{});
  const CameraPose pose{0.0, 0.0, 1.0, 0.0, 0.4, 0.0};
  const Projection centre = projector.project(pose, {c.cx, c.cy});
  ASSERT_TRUE(centre.point);
  EXPECT_NEAR(centre.point->p_body.x(), 1.0 / std::tan(0.4), 1e-9);
  EXPECT_NEAR(centre.point->p_body.y(), 0.0, 1e-9);
  // Positive yaw looks left: the centre pixel lands at positive y.
  const Projection left = projector.project({0.0, 0.0, 1.0, 0.0, 0.4, 0.3}, {c.cx, c.cy});
  ASSERT_TRUE(left.point);
  EXPECT_GT(left.point->p_body.y(), 0.5);
  // A pixel right of the centre (u up) sees the ground right of the axis (y down).
  const Projection right = projector.project(pose, {c.cx + 100.0, c.cy});
  ASSERT_TRUE(right.point);
  EXPECT_LT(right.point->p_body.y(), -0.1);
}

TEST(CameraModel, RaysAboveTheHorizonAreRefusedAndCounted) {
  const Intrinsics c = plumb_bob_camera();
  ProjectionConfig config;
  config.max_range = 9.0;
  const GroundProjector projector(c, config);
  // Looking up 0.1 rad: the top half of the image is sky.
  const CameraPose up{0.0, 0.0, 1.1, 0.0, -0.1, 0.0};
  std::vector<Eigen::Vector2d> pixels;
  for (double u = 0.0; u < c.width; u += 40.0)
    for (double v = 0.0; v < c.cy; v += 40.0) pixels.emplace_back(u, v);
  std::vector<Projection> out;
  ProjectionCounts counts;
  projector.project(up, pixels, out, &counts);
  for (const Projection& p : out) {
    EXPECT_FALSE(p.point);
    EXPECT_EQ(p.refusal, Refusal::AboveHorizon);
  }
  EXPECT_EQ(counts.refused[static_cast<int>(Refusal::AboveHorizon)], static_cast<long>(pixels.size()));
  EXPECT_EQ(counts.projected, 0);

  // Level camera: just below the horizon the ground is beyond range, near the bottom it is not;
  // a pixel outside the image or not finite gives nothing either.
  const CameraPose level{0.0, 0.0, 1.1, 0.0, 0.0, 0.0};
  std::vector<Eigen::Vector2d> mixed = {{c.cx, c.cy - 50.0}, {c.cx, c.cy + 20.0},    {c.cx, c.height - 1.0},
                                        {-1.0, 100.0},       {c.cx, c.height + 0.0}, {std::nan(""), 10.0}};
  ProjectionCounts level_counts;
  projector.project(level, mixed, out, &level_counts);
  EXPECT_EQ(out[0].refusal, Refusal::AboveHorizon);
  EXPECT_FALSE(out[1].point);
  EXPECT_EQ(out[1].refusal, Refusal::BeyondRange);
  EXPECT_TRUE(out[2].point);
  EXPECT_EQ(out[3].refusal, Refusal::OutsideImage);
  EXPECT_EQ(out[4].refusal, Refusal::OutsideImage);
  EXPECT_EQ(out[5].refusal, Refusal::OutsideImage);
  EXPECT_EQ(level_counts.projected, 1);
  EXPECT_EQ(level_counts.refused_total(), 5);
  EXPECT_EQ(level_counts.refused[static_cast<int>(Refusal::OutsideImage)], 3);
  // A camera below the ground sees no ground.
  EXPECT_FALSE(projector.project({0.0, 0.0, -0.1, 0.0, 0.5, 0.0}, {c.cx, c.cy}).point);
}

TEST(CameraModel, InvalidIntrinsicsAreRejected) {
  Intrinsics c = plumb_bob_camera();
  c.fx = 0.0;
  EXPECT_TRUE(check_intrinsics(c));
  EXPECT_THROW(GroundProjector(c, ProjectionConfig{}), std::invalid_argument);
  c = plumb_bob_camera();
  c.distortion[1] = std::nan("");
  EXPECT_TRUE(check_intrinsics(c));
  EXPECT_FALSE(check_intrinsics(plumb_bob_camera()));
}

TEST(CameraModel, PoseRoundTripsThroughIsometry) {
  for (const CameraPose& p : camera_poses(20)) {
    const CameraPose back = camera_pose_of(to_isometry(p));
    EXPECT_NEAR(back.x, p.x, 1e-12);
    EXPECT_NEAR(back.z, p.z, 1e-12);
    EXPECT_NEAR(back.roll, p.roll, 1e-12);
    EXPECT_NEAR(back.pitch, p.pitch, 1e-12);
    EXPECT_NEAR(back.yaw, p.yaw, 1e-12);
  }
}

TEST(CameraModel, KinematicChainPlacesTheCamera) {
  RobotKinematics robot;
  robot.torso_pivot_height = 0.5;
  robot.neck_offset = {0.02, 0.0, 0.4};
  robot.camera_offset = {0.06, 0.0, 0.05};
  robot.camera_mount_pitch = 0.1;
  // Upright, head straight: offsets add up, the mount pitch is the camera's pitch.
  CameraPose p = camera_pose_of(robot, {}, {});
  EXPECT_NEAR(p.x, 0.08, 1e-12);
  EXPECT_NEAR(p.z, 0.95, 1e-12);
  EXPECT_NEAR(p.pitch, 0.1, 1e-12);
  EXPECT_NEAR(robot.neck_height(), 0.9, 1e-12);
  // Head pitched down 0.5: the camera turns about the neck joint.
  p = camera_pose_of(robot, {0.0, 0.5}, {});
  EXPECT_NEAR(p.pitch, 0.6, 1e-12);
  EXPECT_NEAR(p.x, 0.02 + 0.06 * std::cos(0.5) + 0.05 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(p.z, 0.9 - 0.06 * std::sin(0.5) + 0.05 * std::cos(0.5), 1e-12);
  // Head yawed left: the camera is left of the neck and looks left.
  p = camera_pose_of(robot, {0.4, 0.0}, {});
  EXPECT_NEAR(p.yaw, 0.4, 1e-12);
  EXPECT_NEAR(p.y, 0.06 * std::sin(0.4), 1e-12);
  // Torso leaning forward 0.1 about the pivot: the neck moves forward by 0.4 sin(0.1) and more.
  p = camera_pose_of(robot, {}, {0.0, 0.1});
  EXPECT_NEAR(p.pitch, 0.2, 1e-12);
  EXPECT_GT(p.x, 0.08 + 0.4 * std::sin(0.1) - 1e-3);
  // Torso rolled: the camera moves to the right (-y) for a positive roll.
  p = camera_pose_of(robot, {}, {0.05, 0.0});
  EXPECT_LT(p.y, -0.02);
  EXPECT_NEAR(p.roll, 0.05, 1e-3);  // not exactly: the mount pitch comes after the roll in the chain
}

/// The sample covariance of the ground point of `pixel` under Gaussian pixel and angle noise.
Eigen::Matrix2d monte_carlo_covariance(const GroundProjector& exact, const CameraPose& pose,
                                       const Eigen::Vector2d& pixel, const ProjectionConfig& noise,
                                       int samples) {
  std::mt19937 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < samples; ++k) {
    CameraPose p = pose;
    p.roll += noise.pose_sigma.roll * unit(rng);
    p.pitch += noise.pose_sigma.pitch * unit(rng);
    p.yaw += noise.pose_sigma.yaw * unit(rng);
    const Eigen::Vector2d px = pixel + noise.pixel_sigma * Eigen::Vector2d(unit(rng), unit(rng));
    const Projection g = exact.project(p, px);
    if (g.point) points.push_back(g.point->p_body);
  }
  EXPECT_GT(points.size(), static_cast<std::size_t>(samples * 0.99));
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  return cov / static_cast<double>(points.size() - 1);
}

TEST(CameraModel, PropagatedCovarianceMatchesMonteCarlo) {
  const Intrinsics c = plumb_bob_camera();
  ProjectionConfig noise;
  noise.max_range = 50.0;
  noise.pixel_sigma = 1.5;
  noise.pose_sigma = {0.004, 0.006, 0.005};
  const GroundProjector projector(c, noise);
  const CameraPose pose{0.05, 0.0, 1.1, 0.02, 0.45, 0.3};
  // Near, mid, far, off-axis pixels: near points are dominated by the pixel noise, far ones by tilt.
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(320, 450), Eigen::Vector2d(301.5, 300.0),
                                       Eigen::Vector2d(100.0, 200.0), Eigen::Vector2d(560.0, 120.0)}) {
    const Projection g = projector.project(pose, pixel);
    ASSERT_TRUE(g.point);
    const Eigen::Matrix2d mc = monte_carlo_covariance(projector, pose, pixel, noise, 40000);
    const Eigen::Matrix2d& linear = g.point->covariance;
    // Within 6 %: sampling error of 40000 draws is about 1 %, the rest is the projection's curvature.
    EXPECT_LT((linear - mc).norm(), 0.06 * mc.norm())
        << "pixel " << pixel.transpose() << " at " << g.point->p_body.transpose() << "\nlinear\n"
        << linear << "\nMonte Carlo\n"
        << mc;
  }
  // Without any noise there is no uncertainty; with angular noise alone a far point is mostly
  // uncertain along its line of sight.
  ProjectionConfig tilt_only;
  tilt_only.pixel_sigma = 0.0;
  tilt_only.pose_sigma = {0.0, 0.01, 0.0};
  const GroundProjector tilt(c, tilt_only);
  const Projection far = tilt.project({0.0, 0.0, 1.1, 0.0, 0.2, 0.0}, {c.cx, c.cy});
  ASSERT_TRUE(far.point);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(far.point->covariance);
  const Eigen::Vector2d along = far.point->p_body.normalized();
  EXPECT_GT(std::abs(eig.eigenvectors().col(1).dot(along)), 0.999);
  EXPECT_GT(eig.eigenvalues()(1), 100.0 * std::max(eig.eigenvalues()(0), 1e-12));
}

}  // namespace
}  // namespace ilm::camera
