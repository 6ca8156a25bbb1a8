#include "ilm/camera/ground_projection.hpp"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace ilm::camera {
namespace {

cv::Matx33d camera_matrix(const Intrinsics& c) {
  return {c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0};
}

cv::Mat distortion_coefficients(const Intrinsics& c) {
  const auto& k = c.distortion;
  if (c.model == DistortionModel::Equidistant) return (cv::Mat_<double>(4, 1) << k[0], k[1], k[2], k[3]);
  return (cv::Mat_<double>(5, 1) << k[0], k[1], k[2], k[3], k[4]);
}

/// Iterate the undistortion to convergence, not OpenCV's default 5 steps: with real lens
/// distortion 5 steps leave errors of a few hundredths of a pixel at the image's edge, which a
/// ground point 8 m away turns into centimetres.
const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10);

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace

AngularSigmas camera_orientation_sigmas(const SensorErrors& e) {
  return {e.imu_tilt_sigma, std::hypot(e.imu_tilt_sigma, e.head_pitch_sigma), e.head_yaw_sigma};
}

const char* to_string(Refusal refusal) {
  switch (refusal) {
    case Refusal::OutsideImage:
      return "outside_image";
    case Refusal::AboveHorizon:
      return "above_horizon";
    case Refusal::BeyondRange:
      return "beyond_range";
    case Refusal::NotInvertible:
      return "not_invertible";
  }
  return "unknown";
}

long ProjectionCounts::refused_total() const {
  long sum = 0;
  for (long n : refused) sum += n;
  return sum;
}

void ProjectionCounts::add(const ProjectionCounts& other) {
  projected += other.projected;
  for (int i = 0; i < kRefusalCount; ++i) refused[i] += other.refused[i];
}

GroundProjector::GroundProjector(const Intrinsics& intrinsics, const ProjectionConfig& config)
    : intrinsics_(intrinsics), config_(config) {
  if (const auto error = check_intrinsics(intrinsics))
    throw std::invalid_argument("camera intrinsics: " + *error);
}

void GroundProjector::undistort(const std::vector<Eigen::Vector2d>& pixels,
                                std::vector<Eigen::Vector2d>& normalized) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  normalized.assign(pixels.size(), Eigen::Vector2d(nan, nan));
  if (pixels.empty()) return;
  std::vector<cv::Point2d> src(pixels.size()), dst;
  for (std::size_t i = 0; i < pixels.size(); ++i) src[i] = {pixels[i].x(), pixels[i].y()};
  const cv::Matx33d k = camera_matrix(intrinsics_);
  const cv::Mat d = distortion_coefficients(intrinsics_);
  if (intrinsics_.model == DistortionModel::Equidistant)
    cv::fisheye::undistortPoints(src, dst, k, d, cv::noArray(), cv::noArray(), kUndistortCriteria);
  else
    cv::undistortPoints(src, dst, k, d, cv::noArray(), cv::noArray(), kUndistortCriteria);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2d n(dst[i].x, dst[i].y);
    // The iteration may stop on a point that is not the pixel's preimage (far outside the lens's
    // calibrated region, where the model folds back): check it by the forward model.
    if (n.allFinite() && (to_pixel(intrinsics_, n) - pixels[i]).norm() <= config_.max_reprojection_error)
      normalized[i] = n;
  }
}

Projection GroundProjector::project(const CameraPose& pose, const Eigen::Vector2d& pixel) const {
  std::vector<Projection> out;
  project(pose, {pixel}, out);
  return out.front();
}

void GroundProjector::project(const CameraPose& pose, const std::vector<Eigen::Vector2d>& pixels,
                              std::vector<Projection>& out, ProjectionCounts* counts) const {
  out.assign(pixels.size(), Projection{});
  std::vector<Eigen::Vector2d> inside;
  std::vector<std::size_t> index_of;
  inside.reserve(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (pixels[i].allFinite() && intrinsics_.contains(pixels[i])) {
      inside.push_back(pixels[i]);
      index_of.push_back(i);
    } else {
      out[i].refusal = Refusal::OutsideImage;
    }
  }
  std::vector<Eigen::Vector2d> normalized;
  undistort(inside, normalized);
  for (std::size_t j = 0; j < inside.size(); ++j)
    out[index_of[j]] = intersect(pose, inside[j], normalized[j]);
  if (!counts) return;
  for (const Projection& p : out) {
    if (p.point)
      ++counts->projected;
    else
      ++counts->refused[static_cast<int>(p.refusal)];
  }
}

Projection GroundProjector::intersect(const CameraPose& pose, const Eigen::Vector2d& /*pixel*/,
                                      const Eigen::Vector2d& normalized) const {
  Projection out;
  if (!normalized.allFinite()) {
    out.refusal = Refusal::NotInvertible;
    return out;
  }
  const Eigen::Matrix3d r_body_link = rotation_rpy(pose.roll, pose.pitch, pose.yaw);
  const Eigen::Vector3d q = link_from_optical() * Eigen::Vector3d(normalized.x(), normalized.y(), 1.0);
  const Eigen::Vector3d d = r_body_link * q;  // the ray in the body frame, |d| >= 1
  const Eigen::Vector3d c = pose.position();
  // Below the horizon by at least min_depression, from a camera above the ground.
  if (!(c.z() > 0.0) || !(-d.z() >= std::sin(config_.min_depression) * d.norm())) {
    out.refusal = Refusal::AboveHorizon;
    return out;
  }
  const double s = -c.z() / d.z();
  const Eigen::Vector2d p = c.head<2>() + s * d.head<2>();
  if (!(p.norm() <= config_.max_range)) {
    out.refusal = Refusal::BeyondRange;
    return out;
  }
  // Jacobian of p = c_xy - c_z d_xy / d_z with respect to the ray d.
  Eigen::Matrix<double, 2, 3> dp_dd;
  dp_dd << s, 0.0, c.z() * d.x() / (d.z() * d.z()), 0.0, s, c.z() * d.y() / (d.z() * d.z());
  // The pixel: d = R L (x_n, y_n, 1), and (x_n, y_n) = distort^-1(K^-1 pixel).
  const Eigen::Matrix2d dn_dpixel = distortion_jacobian(intrinsics_, normalized).inverse() *
                                    Eigen::Vector2d(1.0 / intrinsics_.fx, 1.0 / intrinsics_.fy).asDiagonal();
  const Eigen::Matrix<double, 3, 2> dd_dn = r_body_link * link_from_optical().leftCols<2>();
  const Eigen::Matrix2d j_pixel = dp_dd * dd_dn * dn_dpixel;
  // The orientation: d/droll Rz Ry Rx q = R (e_x x q); d/dpitch = Rz (e_y x Ry Rx q); d/dyaw = e_z x d.
  const Eigen::Matrix3d rz = rotation_rpy(0.0, 0.0, pose.yaw);
  const Eigen::Vector3d ry_rx_q = rotation_rpy(pose.roll, pose.pitch, 0.0) * q;
  const Eigen::Vector2d j_roll = dp_dd * (r_body_link * Eigen::Vector3d::UnitX().cross(q));
  const Eigen::Vector2d j_pitch = dp_dd * (rz * Eigen::Vector3d::UnitY().cross(ry_rx_q));
  const Eigen::Vector2d j_yaw = dp_dd * (skew(Eigen::Vector3d::UnitZ()) * d);
  const double pixel_var = config_.pixel_sigma * config_.pixel_sigma;
  const AngularSigmas& a = config_.pose_sigma;
  GroundPoint g;
  g.p_body = p;
  g.covariance = pixel_var * j_pixel * j_pixel.transpose() + a.roll * a.roll * j_roll * j_roll.transpose() +
                 a.pitch * a.pitch * j_pitch * j_pitch.transpose() +
                 a.yaw * a.yaw * j_yaw * j_yaw.transpose();
  out.point = g;
  return out;
}

std::optional<Eigen::Vector2d> project_to_pixel(const Intrinsics& intrinsics, const CameraPose& pose,
                                                const Eigen::Vector3d& p_body) {
  // The point in the optical frame: its depth decides whether it is in front of the camera.
  const Eigen::Matrix3d r_body_optical = rotation_rpy(pose.roll, pose.pitch, pose.yaw) * link_from_optical();
  const Eigen::Vector3d p_optical = r_body_optical.transpose() * (p_body - pose.position());
  if (!(p_optical.z() > 1e-6)) return std::nullopt;
  const Eigen::Vector2d n = p_optical.head<2>() / p_optical.z();
  // Past the radius where the lens model folds back (its Jacobian's determinant turns negative),
  // no real lens images the point there.
  if (!(distortion_jacobian(intrinsics, n).determinant() > 0.0)) return std::nullopt;
  const std::vector<cv::Point3d> object{{p_optical.x(), p_optical.y(), p_optical.z()}};
  std::vector<cv::Point2d> image;
  const cv::Matx33d k = camera_matrix(intrinsics);
  const cv::Mat d = distortion_coefficients(intrinsics);
  const cv::Vec3d zero(0.0, 0.0, 0.0);
  if (intrinsics.model == DistortionModel::Equidistant)
    cv::fisheye::projectPoints(object, image, zero, zero, k, d);
  else
    cv::projectPoints(object, zero, zero, k, d, image);
  const Eigen::Vector2d pixel(image.front().x, image.front().y);
  if (!pixel.allFinite() || !intrinsics.contains(pixel)) return std::nullopt;
  return pixel;
}

}  // namespace ilm::camera
