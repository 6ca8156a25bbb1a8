#pragma once
// Shared helpers of the unit tests: pose comparison with a wrapped heading, fixed-seed generators,
// random poses on a field and synthetic body/world point pairs. Header-only.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <ostream>
#include <random>
#include <vector>

#include "ilm/core/estimation/pose_estimation.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/core/model/pose2.hpp"

namespace ilm {

// Readable names in GoogleTest messages instead of "4-byte object <02-00 00-00>".
inline void PrintTo(PoseEstimator m, std::ostream* os) {
  *os << (m == PoseEstimator::Kabsch ? "Kabsch" : "Dlt");
}
inline void PrintTo(PoseFitStatus s, std::ostream* os) {
  const char* names[] = {"Ok", "TooFewPoints", "Degenerate", "InvalidInput"};
  const int i = static_cast<int>(s);
  *os << (i >= 0 && i < 4 ? names[i] : "PoseFitStatus(?)");
}
inline void PrintTo(CorrectionOutcome c, std::ostream* os) {
  const char* names[] = {"Applied", "Gated", "Reset", "Invalid"};
  const int i = static_cast<int>(c);
  *os << (i >= 0 && i < 4 ? names[i] : "CorrectionOutcome(?)");
}
inline void PrintTo(LandmarkType t, std::ostream* os) {
  const char* names[] = {"L", "T", "X", "GoalPost"};
  const int i = static_cast<int>(t);
  *os << (i >= 0 && i < kLandmarkTypeCount ? names[i] : "LandmarkType(?)");
}

}  // namespace ilm

namespace ilm::test {

/// The seed every test uses unless it needs several independent streams.
inline constexpr unsigned kDefaultSeed = 20240607u;

/// A deterministic generator: tests never depend on the clock or on std::random_device.
inline std::mt19937 make_rng(unsigned seed = kDefaultSeed) {
  return std::mt19937(seed);
}

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// The RoboCup AdultSize landmark map, built once.
inline const FieldMap& adult_map() {
  static const FieldMap map = FieldMap::from_dimensions(FieldDimensions::adult_size());
  return map;
}

/// A pose anywhere on the field (boundary included), heading uniform in [-pi, pi).
inline Pose2 random_pose(std::mt19937& rng, const FieldDimensions& field = FieldDimensions::adult_size()) {
  const double x = uniform(rng, -field.field_length / 2.0, field.field_length / 2.0);
  const double y = uniform(rng, -field.field_width / 2.0, field.field_width / 2.0);
  return {x, y, uniform(rng, -M_PI, M_PI)};
}

/// Parallel arrays of matched points: world[i] = T_world_body.transform(body[i]) + noise_i.
struct PointPairs {
  std::vector<Eigen::Vector2d> body;
  std::vector<Eigen::Vector2d> world;
  int size() const { return static_cast<int>(body.size()); }
};

/// `n` body points spread over a camera-like region in front of the robot (x in [0.3, 7] m,
/// y in [-5, 5] m), mapped into the world by `T_world_body`, with uniform +-`noise` [m] added to
/// each world coordinate.
inline PointPairs make_pairs(const Pose2& T_world_body, int n, std::mt19937& rng, double noise = 0.0) {
  PointPairs pairs;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p_body(uniform(rng, 0.3, 7.0), uniform(rng, -5.0, 5.0));
    Eigen::Vector2d p_world = T_world_body.transform(p_body);
    if (noise > 0.0) p_world += Eigen::Vector2d(uniform(rng, -noise, noise), uniform(rng, -noise, noise));
    pairs.body.push_back(p_body);
    pairs.world.push_back(p_world);
  }
  return pairs;
}

/// Position within `pos_tol` [m] per axis and heading within `angle_tol` [rad] after wrapping.
inline ::testing::AssertionResult pose_near(const char* actual_expr, const char* expected_expr, const char*,
                                            const char*, const Pose2& actual, const Pose2& expected,
                                            double pos_tol, double angle_tol) {
  const double dx = actual.x - expected.x, dy = actual.y - expected.y;
  const double dtheta = wrap_angle(actual.theta - expected.theta);
  if (std::abs(dx) <= pos_tol && std::abs(dy) <= pos_tol && std::abs(dtheta) <= angle_tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << actual_expr << " = (" << actual.x << ", " << actual.y << ", " << actual.theta << ") is not near "
         << expected_expr << " = (" << expected.x << ", " << expected.y << ", " << expected.theta << "): dx "
         << dx << ", dy " << dy << " (tol " << pos_tol << "), wrapped dtheta " << dtheta << " (tol "
         << angle_tol << ")";
}

}  // namespace ilm::test

#define EXPECT_POSE_NEAR(actual, expected, pos_tol, angle_tol) \
  EXPECT_PRED_FORMAT4(::ilm::test::pose_near, actual, expected, pos_tol, angle_tol)
#define ASSERT_POSE_NEAR(actual, expected, pos_tol, angle_tol) \
  ASSERT_PRED_FORMAT4(::ilm::test::pose_near, actual, expected, pos_tol, angle_tol)
