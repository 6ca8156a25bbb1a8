#include "ilm/camera/intrinsics.hpp"

#include <cmath>

namespace ilm::camera {

std::optional<DistortionModel> distortion_model_from_string(const std::string& name) {
  if (name == "plumb_bob") return DistortionModel::PlumbBob;
  if (name == "equidistant") return DistortionModel::Equidistant;
  return std::nullopt;
}

const char* to_string(DistortionModel model) {
  return model == DistortionModel::Equidistant ? "equidistant" : "plumb_bob";
}

std::optional<std::string> check_intrinsics(const Intrinsics& c) {
  if (!(std::isfinite(c.fx) && c.fx > 0.0 && std::isfinite(c.fy) && c.fy > 0.0))
    return std::string("focal lengths fx, fy must be finite and > 0");
  if (!(std::isfinite(c.cx) && std::isfinite(c.cy)))
    return std::string("principal point cx, cy must be finite");
  if (c.width <= 0 || c.height <= 0) return std::string("width and height must be > 0");
  for (double k : c.distortion)
    if (!std::isfinite(k)) return std::string("distortion coefficients must be finite");
  return std::nullopt;
}

Eigen::Vector2d distort(const Intrinsics& c, const Eigen::Vector2d& n) {
  const auto& k = c.distortion;
  const double x = n.x(), y = n.y(), r2 = x * x + y * y;
  if (c.model == DistortionModel::Equidistant) {
    // cv::fisheye: theta = atan(r), theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8).
    const double r = std::sqrt(r2);
    if (r < 1e-12) return n;
    const double theta = std::atan(r), t2 = theta * theta;
    const double theta_d = theta * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
    return n * (theta_d / r);
  }
  // OpenCV's radial-tangential model (k1, k2, p1, p2, k3).
  const double radial = 1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  const double p1 = k[2], p2 = k[3];
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Matrix2d distortion_jacobian(const Intrinsics& c, const Eigen::Vector2d& n) {
  // Central differences: the distortion is a smooth polynomial (or atan) of n, and h = 1e-6 in
  // normalized units (about 1e-3 px) keeps the truncation error near 1e-12.
  constexpr double h = 1e-6;
  Eigen::Matrix2d j;
  j.col(0) = (distort(c, n + Eigen::Vector2d(h, 0.0)) - distort(c, n - Eigen::Vector2d(h, 0.0))) / (2.0 * h);
  j.col(1) = (distort(c, n + Eigen::Vector2d(0.0, h)) - distort(c, n - Eigen::Vector2d(0.0, h))) / (2.0 * h);
  return j;
}

Eigen::Vector2d to_pixel(const Intrinsics& c, const Eigen::Vector2d& normalized) {
  const Eigen::Vector2d d = distort(c, normalized);
  return {c.fx * d.x() + c.cx, c.fy * d.y() + c.cy};
}

}  // namespace ilm::camera
