#include "ilm/core/team/standing_teammates.hpp"

#include <cmath>

namespace ilm {

std::vector<Eigen::Vector2d> standing_teammates(const std::vector<Teammate>& teammates,
                                                const StandingTeammatesConfig& config) {
  std::vector<Eigen::Vector2d> out;
  for (const Teammate& mate : teammates) {
    const TeammateSample& s = mate.sample;
    if (!s.localized || mate.age > config.max_age) continue;
    const Eigen::Vector2d position = s.pose.translation();
    const double variance = 0.5 * (s.covariance(0, 0) + s.covariance(1, 1));
    if (!position.allFinite() || !std::isfinite(variance) || variance < 0.0) continue;
    if (std::sqrt(variance) > config.max_position_sigma) continue;
    out.push_back(position);
  }
  return out;
}

}  // namespace ilm
