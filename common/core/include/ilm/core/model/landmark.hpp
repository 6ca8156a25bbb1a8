#pragma once
// Field landmarks and their observations (paper, "Data Association").

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>

namespace ilm {

/// The landmark classes the detector reports: L corners, T junctions, X crosses and goal posts.
enum class LandmarkType : std::uint8_t { L = 0, T = 1, X = 2, GoalPost = 3 };
inline constexpr int kLandmarkTypeCount = 4;

/// "L", "T", "X", "goalpost": the spelling used in logs and YAML.
std::string_view to_string(LandmarkType type);
/// Parses the log/YAML spelling; nullopt for anything else.
std::optional<LandmarkType> landmark_type_from_string(std::string_view text);
/// True for one of the four enumerators (a value cast from an integer may be none of them).
inline bool is_valid(LandmarkType type) {
  return static_cast<int>(type) < kLandmarkTypeCount;
}

/// A landmark of the field map, in the world frame (origin at the centre spot, x toward the
/// opponent goal, y to the left of that).
struct Landmark {
  int id = -1;  ///< stable index into FieldMap::landmarks
  LandmarkType type = LandmarkType::L;
  Eigen::Vector2d p_world = Eigen::Vector2d::Zero();  ///< [m]
};

/// One detected landmark, in the robot body frame (x forward, y left).
struct Observation {
  LandmarkType type = LandmarkType::L;
  Eigen::Vector2d p_body = Eigen::Vector2d::Zero();  ///< [m]
  double confidence = 1.0;  ///< detector score in (0, 1]; used as the pose-estimation weight
  /// [m^2] covariance of p_body when the detector knows it (a camera projection propagates its
  /// pixel and pose errors, docs/camera.md); all zero = not given, the paper's equal weights.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();

  bool has_covariance() const { return !covariance.isZero(0.0); }
};

}  // namespace ilm
