// Measurement update of the aMCL (Probabilistic Robotics Table 8.3, lines 5-8): weight every
// particle by the likelihood of the frame and track the short- and long-term likelihood averages.
#include <algorithm>
#include <cmath>
#include <limits>

#include "ilm/core/amcl/amcl.hpp"

namespace ilm {
namespace {

bool usable(const Observation& o) {
  return is_valid(o.type) && o.p_body.allFinite() && std::isfinite(o.confidence) && o.confidence >= 0.0;
}

/// Squared distance [m^2] from p_world to the nearest of `candidates` (infinity when none).
double nearest_squared(const std::vector<Eigen::Vector2d>& candidates, const Eigen::Vector2d& p_world) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& q : candidates) best = std::min(best, (q - p_world).squaredNorm());
  return best;
}

}  // namespace

double Amcl::frame_likelihood(const Pose2& T_world_body, const Observation* observations, int count,
                              double& per_observation) const {
  // Typed nearest-neighbour association as seen from the particle: an L only explains an L.
  // p(z_j | x) = exp(-d^2 / 2 sigma^2) + floor (Gaussian in x/y plus a random-measurement floor,
  // cf. Table 6.4's z_hit / z_rand mixture); log p(z | x) = sum_j confidence_j * log p(z_j | x).
  const double inv_two_sigma_sq = 0.5 / (config_.measurement_sigma * config_.measurement_sigma);
  double log_likelihood = 0.0, total_confidence = 0.0;
  for (int j = 0; j < count; ++j) {
    const Observation& o = observations[j];
    const Eigen::Vector2d p_world = T_world_body.transform(o.p_body);
    const double d_sq = nearest_squared(landmarks_by_type_[static_cast<int>(o.type)], p_world);
    const double p = std::exp(-d_sq * inv_two_sigma_sq) + config_.likelihood_floor;
    log_likelihood += o.confidence * std::log(p);
    total_confidence += o.confidence;
  }
  // The per-observation (geometric mean) likelihood does not depend on how many landmarks are in
  // view, so w_slow and w_fast compare fits, not frame sizes.
  per_observation = total_confidence > 0.0 ? std::exp(log_likelihood / total_confidence) : 1.0;
  return log_likelihood;
}

bool Amcl::weigh(const Observation* observations, int count, double& mean_likelihood) {
  for (int j = 0; j < count; ++j)
    if (!usable(observations[j])) return false;
  const int m = static_cast<int>(particles_.size());
  double max_log = -std::numeric_limits<double>::infinity();
  mean_likelihood = 0.0;
  for (int i = 0; i < m; ++i) {
    double per_observation = 0.0;
    const double log_w = frame_likelihood(particles_[i].pose, observations, count, per_observation);
    // Table 8.3 line 7 weights by p(z | x); without resampling every step the prior weight carries.
    weights_[i] = particles_[i].weight > 0.0 ? std::log(particles_[i].weight) + log_w
                                             : -std::numeric_limits<double>::infinity();
    max_log = std::max(max_log, weights_[i]);
    mean_likelihood += particles_[i].weight * per_observation;  // line 8: w_avg (weighted by the prior)
  }
  if (!std::isfinite(max_log)) {  // every weight vanished: start over from uniform weights
    for (AmclParticle& p : particles_) p.weight = 1.0 / static_cast<double>(m);
    return true;
  }
  double total = 0.0;
  for (int i = 0; i < m; ++i) total += weights_[i] = std::exp(weights_[i] - max_log);
  for (int i = 0; i < m; ++i) particles_[i].weight = weights_[i] / total;
  return true;
}

void Amcl::update_averages(double mean_likelihood) {
  // Table 8.3 lines 11-12; both start at the first average (with 0 the ratio is undefined).
  if (!averages_initialized_) {
    estimate_.w_slow = estimate_.w_fast = mean_likelihood;
    averages_initialized_ = true;
    return;
  }
  estimate_.w_slow += config_.alpha_slow * (mean_likelihood - estimate_.w_slow);
  estimate_.w_fast += config_.alpha_fast * (mean_likelihood - estimate_.w_fast);
}

const AmclEstimate& Amcl::measurement_update(double t, const Observation* observations, int count) {
  estimate_.time = t;
  estimate_.resampled = false;
  estimate_.injected = 0;
  estimate_.observations_used = 0;
  if (count <= 0 || observations == nullptr) {  // nothing seen: the cloud only moved
    compute_estimate();
    return estimate_;
  }
  double mean_likelihood = 0.0;
  if (!weigh(observations, count, mean_likelihood)) {
    compute_estimate();
    estimate_.status = AmclStatus::InvalidInput;
    return estimate_;
  }
  estimate_.observations_used = count;
  update_averages(mean_likelihood);
  for (int i = 0; i < static_cast<int>(particles_.size()); ++i) weights_[i] = particles_[i].weight;
  estimate_.effective_sample_size = effective_sample_size(weights_.data(), static_cast<int>(weights_.size()));
  compute_estimate();  // the weighted set is the posterior: estimate before resampling adds noise
  resample();
  return estimate_;
}

}  // namespace ilm
