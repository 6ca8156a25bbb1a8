#pragma once
// Pixel -> field point: the perception adapter's projection (inverse perspective mapping). A
// detected feature's pixel is undistorted into a ray (cv::undistortPoints), the ray is turned into
// the body frame by the camera's pose and intersected with the field plane z = 0. Each point
// carries a 2 x 2 covariance propagated, through the projection's Jacobian, from the pixel noise
// and from the uncertainty of the camera's orientation (IMU tilt, head encoders): far points are
// uncertain mostly in range, since a ray that grazes the ground moves far for a small tilt.
//
// A pixel gives no point when it lies outside the image, when its ray points at or above the
// horizon (or within min_depression of it), when the ground it meets is beyond max_range, or when
// the lens model cannot be inverted there; each case is counted.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "ilm/camera/camera_pose.hpp"
#include "ilm/camera/intrinsics.hpp"

namespace ilm::camera {

/// Standard deviations of the camera orientation's error [rad].
struct AngularSigmas {
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

/// A robot's sensor errors (standard deviations), as its robot file gives them.
struct SensorErrors {
  double pixel_sigma = 1.5;                      ///< [px] the detector's error on u and on v
  double imu_tilt_sigma = 0.5 * M_PI / 180.0;    ///< [rad] IMU roll and pitch of the torso
  double head_yaw_sigma = 0.3 * M_PI / 180.0;    ///< [rad] head yaw encoder
  double head_pitch_sigma = 0.3 * M_PI / 180.0;  ///< [rad] head pitch encoder
};

/// The camera orientation's sigmas the sensor errors give, to first order: the torso's tilt
/// error is a rotation about a horizontal axis, which the camera sees as roll and pitch of that
/// sigma whatever the head's yaw (when the IMU's roll and pitch errors are alike); the head
/// pitch encoder adds to the pitch, the yaw encoder is the yaw. The small shift of the camera a
/// tilt about the hips causes (about 0.6 m x the tilt) is left out.
AngularSigmas camera_orientation_sigmas(const SensorErrors& errors);

struct ProjectionConfig {
  double max_range = 10.0;  ///< [m] ground points farther from the body origin are refused
  /// [rad] a ray must point at least this far below the horizon: near it, the range explodes.
  double min_depression = 0.5 * M_PI / 180.0;
  double pixel_sigma = 1.0;  ///< [px] detector noise on u and on v
  AngularSigmas pose_sigma;  ///< the camera orientation's uncertainty
  /// [px] an undistorted pixel must reproject to within this of the pixel (else: NotInvertible).
  double max_reprojection_error = 1e-3;
};

enum class Refusal {
  OutsideImage,   ///< the pixel is not inside the image (or not finite)
  AboveHorizon,   ///< the ray does not meet the ground (or grazes it within min_depression)
  BeyondRange,    ///< the ground point is farther than max_range
  NotInvertible,  ///< the lens model cannot be inverted at this pixel
};
inline constexpr int kRefusalCount = 4;
const char* to_string(Refusal refusal);

/// Pixels refused, by reason, and points made.
struct ProjectionCounts {
  long projected = 0;
  std::array<long, kRefusalCount> refused{};
  long refused_total() const;
  void add(const ProjectionCounts& other);
};

struct GroundPoint {
  Eigen::Vector2d p_body = Eigen::Vector2d::Zero();      ///< [m] on z = 0 of the body frame
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< [m^2]
};

/// The ground point of one pixel, or why there is none.
struct Projection {
  std::optional<GroundPoint> point;
  Refusal refusal = Refusal::OutsideImage;  ///< meaningful when !point
};

class GroundProjector {
 public:
  /// `intrinsics` must pass check_intrinsics (throws std::invalid_argument otherwise).
  GroundProjector(const Intrinsics& intrinsics, const ProjectionConfig& config);

  /// One pixel from the camera at `pose` (T_body_camera of the link frame).
  Projection project(const CameraPose& pose, const Eigen::Vector2d& pixel) const;
  /// A frame's pixels at one pose, undistorted in one call. out[i] is pixels[i]'s projection;
  /// `counts` (when given) is added to.
  void project(const CameraPose& pose, const std::vector<Eigen::Vector2d>& pixels,
               std::vector<Projection>& out, ProjectionCounts* counts = nullptr) const;

  /// Normalized coordinates (x/z, y/z in the optical frame) of each pixel: cv::undistortPoints,
  /// iterated to convergence. NaN where the lens model cannot be inverted.
  void undistort(const std::vector<Eigen::Vector2d>& pixels, std::vector<Eigen::Vector2d>& normalized) const;

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const ProjectionConfig& config() const { return config_; }

 private:
  Projection intersect(const CameraPose& pose, const Eigen::Vector2d& pixel,
                       const Eigen::Vector2d& normalized) const;
  Intrinsics intrinsics_;
  ProjectionConfig config_;
};

/// The forward model, for the simulator and the tests: the pixel at which the camera at `pose`
/// sees the body-frame point `p_body` (3D), with cv::projectPoints (or cv::fisheye::projectPoints);
/// nullopt when the point is behind the camera or its pixel is outside the image.
std::optional<Eigen::Vector2d> project_to_pixel(const Intrinsics& intrinsics, const CameraPose& pose,
                                                const Eigen::Vector3d& p_body);

}  // namespace ilm::camera
