#include "ilm/core/tracking/single_landmark_fix.hpp"

#include <cmath>
#include <limits>

#include "estimation/rigid_transform.hpp"

namespace ilm {

bool single_landmark_fix(const FieldMap& map, const Observation& observation, const Pose2& prior,
                         double position_sigma, const SingleLandmarkConfig& config, SolveResult& out) {
  if (!(config.gate > 0.0) || !is_valid(observation.type) || !observation.p_body.allFinite() ||
      !prior.is_finite())
    return false;
  const detail::RigidTransform at_prior(prior);
  const Eigen::Vector2d rotated = at_prior.rotate(observation.p_body);  // R b, in world axes
  const Eigen::Vector2d p_world = at_prior(observation.p_body);
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  double second_distance = best_distance;
  for (const Landmark& l : map.landmarks()) {
    if (l.type != observation.type) continue;
    const double d = (l.p_world - p_world).norm();
    if (d < best_distance) {
      second_distance = best_distance;
      best_distance = d;
      best = l.id;
    } else if (d < second_distance) {
      second_distance = d;
    }
  }
  if (best < 0 || best_distance > config.gate || second_distance - best_distance < config.separation)
    return false;

  // p = l - R(theta) b; d p / d theta = -R'(theta) b = (R b).y, -(R b).x.
  const Eigen::Vector2d position = map.landmarks()[best].p_world - rotated;
  const Eigen::Vector2d lever(rotated.y(), -rotated.x());
  const double heading_var = config.heading_sigma * config.heading_sigma;
  out.covariance.topLeftCorner<2, 2>() =
      position_sigma * position_sigma * Eigen::Matrix2d::Identity() + heading_var * lever * lever.transpose();
  out.covariance.block<2, 1>(0, 2) = heading_var * lever;
  out.covariance.block<1, 2>(2, 0) = heading_var * lever.transpose();
  out.covariance(2, 2) = heading_var;
  out.pose = {position.x(), position.y(), prior.theta};
  out.status = SolveStatus::Ok;
  out.iterations = 1;
  out.inliers = 1;
  out.mean_error = best_distance;
  out.outliers_dropped = false;
  out.matches.clear();
  out.matches.push_back({0, best, best_distance});
  return true;
}

}  // namespace ilm
