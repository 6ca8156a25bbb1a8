#include "ilm/sim/odometry.hpp"

#include <cmath>

namespace ilm::sim {

Odometry noisy_odometry(const Odometry& truth, double period, const OdometryNoise& noise, std::mt19937& rng) {
  std::uniform_real_distribution<double> jitter(-noise.increment, noise.increment);
  const double scale = std::sqrt(period / noise.reference_period) / period;
  Odometry u = truth;
  u.v_forward += jitter(rng) * scale;
  u.v_side += jitter(rng) * scale;
  u.yaw_rate += jitter(rng) * scale;
  return u;
}

}  // namespace ilm::sim
