// Resampling of the aMCL: low-variance resampling (Probabilistic Robotics Table 4.4) with the
// random-particle injection of augmented MCL (Table 8.3, lines 9-15).
#include <algorithm>
#include <cmath>

#include "ilm/core/amcl/amcl.hpp"

namespace ilm {

double effective_sample_size(const double* weights, int n) {
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) sum_sq += weights[i] * weights[i];
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

void low_variance_resample(const double* weights, int n, int count, double r01, int* out_indices) {
  if (n <= 0 || count <= 0) return;
  // Table 4.4: one random offset r in [0, 1/count), then count equally spaced pointers U = r + m/count
  // walk the cumulative weights; particle i is hit floor or ceil of count * w_i times.
  const double step = 1.0 / static_cast<double>(count);
  const double r = std::clamp(r01, 0.0, 1.0) * step;
  double cumulative = weights[0];
  int i = 0;
  for (int m = 0; m < count; ++m) {
    const double u = r + static_cast<double>(m) * step;
    while (u > cumulative && i < n - 1) cumulative += weights[++i];
    out_indices[m] = i;
  }
}

void Amcl::resample() {
  const int m = static_cast<int>(particles_.size());
  // Table 8.3 line 10: with probability max(0, 1 - w_fast / w_slow) a draw is a random pose.
  const double p_inject =
      estimate_.w_slow > 0.0 ? std::max(0.0, 1.0 - estimate_.w_fast / estimate_.w_slow) : 0.0;
  const bool depleted = estimate_.effective_sample_size < config_.resample_threshold * static_cast<double>(m);
  if (!depleted && p_inject <= 0.0) return;
  // The number of random draws is binomial; the others come from the weights by Table 4.4.
  int injected = 0;
  for (int k = 0; k < m; ++k) injected += unit_(rng_) < p_inject ? 1 : 0;
  const int drawn = m - injected;
  low_variance_resample(weights_.data(), m, drawn, unit_(rng_), indices_.data());
  const double uniform_weight = 1.0 / static_cast<double>(m);
  for (int k = 0; k < drawn; ++k) scratch_[k] = {particles_[indices_[k]].pose, uniform_weight};
  for (int k = drawn; k < m; ++k) scratch_[k] = {random_pose(), uniform_weight};
  particles_.swap(scratch_);
  estimate_.resampled = true;
  estimate_.injected = injected;
}

}  // namespace ilm
