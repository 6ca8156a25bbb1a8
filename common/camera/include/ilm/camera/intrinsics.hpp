#pragma once
// A camera's intrinsics as ROS CameraInfo and OpenCV give them: the pinhole matrix (fx, fy, cx, cy),
// the image size and the lens distortion, either plumb-bob (k1, k2, p1, p2, k3: OpenCV's default
// model, ROS's "plumb_bob") or equidistant fisheye (k1, k2, k3, k4: cv::fisheye, ROS's
// "equidistant").
//
// Pixel coordinates are OpenCV's: u right, v down, the centre of the top-left pixel at (0, 0); a
// pixel is inside the image when 0 <= u < width and 0 <= v < height.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

namespace ilm::camera {

enum class DistortionModel {
  PlumbBob,     ///< k1, k2, p1, p2, k3 (radial and tangential)
  Equidistant,  ///< k1, k2, k3, k4 of theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8)
};

/// "plumb_bob" or "equidistant" (the ROS CameraInfo names); nullopt for anything else.
std::optional<DistortionModel> distortion_model_from_string(const std::string& name);
const char* to_string(DistortionModel model);

struct Intrinsics {
  double fx = 600.0, fy = 600.0;  ///< [px] focal lengths
  double cx = 320.0, cy = 240.0;  ///< [px] principal point
  int width = 640, height = 480;  ///< [px] image size
  DistortionModel model = DistortionModel::PlumbBob;
  /// PlumbBob: k1, k2, p1, p2, k3. Equidistant: k1, k2, k3, k4 (the fifth is unused, 0).
  std::array<double, 5> distortion{};

  /// True when (u, v) lies inside the image.
  bool contains(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < width && pixel.y() < height;
  }
};

/// The reason the intrinsics cannot be used (non-finite or non-positive focal length, empty image,
/// non-finite coefficient), nullopt when they can.
std::optional<std::string> check_intrinsics(const Intrinsics& intrinsics);

/// The lens model alone, on normalized coordinates (x/z, y/z of a point in the optical frame):
/// where it lands after distortion, before the pinhole matrix. The same formulas as
/// cv::projectPoints and cv::fisheye::projectPoints (the tests hold them to it).
Eigen::Vector2d distort(const Intrinsics& intrinsics, const Eigen::Vector2d& normalized);

/// d distort / d normalized at `normalized` (central differences of distort()).
Eigen::Matrix2d distortion_jacobian(const Intrinsics& intrinsics, const Eigen::Vector2d& normalized);

/// Normalized coordinates -> pixel: the pinhole matrix after distort().
Eigen::Vector2d to_pixel(const Intrinsics& intrinsics, const Eigen::Vector2d& normalized);

}  // namespace ilm::camera
