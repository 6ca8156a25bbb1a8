#pragma once
// Odometry as the robot's state estimator reports it, with the paper's noise (paper,
// "Simulation"): uniform +-0.02 m on position and +-0.02 rad on heading added every 10 ms, i.e. a
// random walk. Expressed as noisy body-frame velocities over a sample period.

#include <random>

#include "ilm/core/fusion/pose_ekf.hpp"

namespace ilm::sim {

struct OdometryNoise {
  double increment = 0.02;         ///< [m, rad] uniform +-this per reference period
  double reference_period = 0.01;  ///< [s] the paper's 10 ms
};

/// The true velocity plus noise for a sample of length `period` [s]. The increment is scaled with
/// sqrt(period / reference_period) so the drift per second does not depend on the sample rate.
Odometry noisy_odometry(const Odometry& truth, double period, const OdometryNoise& noise, std::mt19937& rng);

}  // namespace ilm::sim
