// ParticleFusion's filter steps on one particle set: motion update, drawing a cloud around a pose,
// Gaussian weighting by a pose estimate, systematic resampling, and the cloud's moments; and the
// config check.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fusion/prediction_steps.hpp"
#include "ilm/core/amcl/amcl.hpp"  // low_variance_resample, effective_sample_size
#include "ilm/core/fusion/particle_fusion.hpp"

namespace ilm {
namespace {

bool finite_above(double value, double min) {
  return std::isfinite(value) && value > min;
}

/// wrap_angle for an angle at most 2 pi outside (-pi, pi] (a wrapped angle plus a small step or
/// minus another wrapped angle): no std::remainder on the per-particle path.
double wrap_near(double a) {
  if (a > M_PI) return a - 2.0 * M_PI;
  if (a <= -M_PI) return a + 2.0 * M_PI;
  return a;
}

}  // namespace

std::optional<std::pair<std::string, std::string>> ParticleFusionConfig::check() const {
  const auto fail = [](const char* field, const char* reason) {
    return std::make_optional(std::make_pair(std::string(field), std::string(reason)));
  };
  if (particles < 2 || particles > 100000) return fail("particles", "must be in [2, 100000]");
  if (!finite_above(position_noise_density, 0.0))
    return fail("position_noise_density",
                "must be > 0 (without motion noise resampling collapses the cloud)");
  if (!finite_above(heading_noise_density, 0.0))
    return fail("heading_noise_density", "must be > 0 (without motion noise resampling collapses the cloud)");
  if (!finite_above(max_prediction_step, 0.0)) return fail("max_prediction_step", "must be > 0");
  if (!(finite_above(resample_threshold, 0.0) && resample_threshold <= 1.0))
    return fail("resample_threshold", "must be in (0, 1]");
  if (!(std::isfinite(mahalanobis_gate) && mahalanobis_gate >= 0.0))
    return fail("mahalanobis_gate", "must be >= 0 (0 disables gating)");
  if (reset_after_rejections < 0) return fail("reset_after_rejections", "must be >= 0 (0 = never reset)");
  return std::nullopt;
}

void ParticleFusionConfig::validate() const {
  if (const auto problem = check())
    throw std::invalid_argument("ParticleFusionConfig." + problem->first + " " + problem->second);
}

void ParticleFusion::predict(FusionParticle* p, FastRng& rng, const Odometry& u, double dt) const {
  // Paper, "Filtering": X_{k+1} = X_k + R3(theta_k) U_k dt, plus per-particle noise of variance
  // q dt per axis (PoseEkf::predict_step's process noise), in steps of at most max_prediction_step
  // (prediction_steps.hpp).
  detail::for_each_prediction_step(dt, config_.max_prediction_step, [&](double h) {
    const double sigma_position = std::sqrt(config_.position_noise_density * h);
    const double sigma_heading = std::sqrt(config_.heading_noise_density * h);
    for (std::size_t i = 0; i < n_; ++i) {
      Pose2& x = p[i].pose;
      const double c = std::cos(x.theta), s = std::sin(x.theta);
      x.x += (c * u.v_forward - s * u.v_side) * h + sigma_position * rng.normal();
      x.y += (s * u.v_forward + c * u.v_side) * h + sigma_position * rng.normal();
      const double turned = u.yaw_rate * h + sigma_heading * rng.normal();
      x.theta = std::abs(turned) < M_PI ? wrap_near(x.theta + turned) : wrap_angle(x.theta + turned);
    }
  });
}

void ParticleFusion::spread(FusionParticle* p, FastRng& rng, const Eigen::Vector3d& variance) {
  // The draws' weighted mean is taken out (as scatter() centres its sample), so that the cloud's
  // mean stays where the pose is held: spread by metres, N draws would otherwise move it by
  // sqrt(variance / N), 0.7 m for 200 particles after 5 s.
  const double sx = std::sqrt(std::max(variance.x(), 0.0)), sy = std::sqrt(std::max(variance.y(), 0.0));
  const double st = std::sqrt(std::max(variance.z(), 0.0));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    scratch_[i].pose = {sx * rng.normal(), sy * rng.normal(), st * rng.normal()};
    mean += p[i].weight * Eigen::Vector3d(scratch_[i].pose.x, scratch_[i].pose.y, scratch_[i].pose.theta);
    total += p[i].weight;
  }
  if (total > 0.0) mean /= total;
  for (std::size_t i = 0; i < n_; ++i) {
    Pose2& x = p[i].pose;
    x.x += scratch_[i].pose.x - mean.x();
    x.y += scratch_[i].pose.y - mean.y();
    x.theta = wrap_angle(x.theta + scratch_[i].pose.theta - mean.z());
  }
}

void ParticleFusion::scatter(FusionParticle* p, FastRng& rng, const Pose2& centre,
                             const Eigen::Matrix3d& covariance) {
  // Draws from N(centre, covariance); a covariance that is not positive definite (reset() does not
  // check it) falls back to its non-negative diagonal.
  Eigen::Matrix3d l = Eigen::Matrix3d::Zero();
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
  if (covariance.allFinite() && llt.info() == Eigen::Success)
    l = llt.matrixL();
  else
    for (int k = 0; k < 3; ++k)
      l(k, k) = std::isfinite(covariance(k, k)) ? std::sqrt(std::max(0.0, covariance(k, k))) : 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n_; ++i) {
    const Eigen::Vector3d offset = l * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    p[i].pose = {offset.x(), offset.y(), offset.z()};  // offsets for now, unwrapped
    sum += offset;
  }
  // Centre the sample on `centre` exactly: the mean is then not off by sqrt(covariance / N).
  const Eigen::Vector3d mean = sum / static_cast<double>(n_);
  const double weight = 1.0 / static_cast<double>(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    Pose2& x = p[i].pose;
    x = {centre.x + x.x - mean.x(), centre.y + x.y - mean.y(), wrap_angle(centre.theta + x.theta - mean.z())};
    p[i].weight = weight;
  }
}

void ParticleFusion::weigh(FusionParticle* p, FastRng& rng, const Pose2& z,
                           const Eigen::Matrix3d& r_inverse) {
  // w_i *= exp(-d_i^T R^-1 d_i / 2), relative to the best particle so that nothing underflows.
  double best = -std::numeric_limits<double>::infinity();
  const double z_theta = wrap_angle(z.theta);  // then every difference is within (-2 pi, 2 pi)
  for (std::size_t i = 0; i < n_; ++i) {
    const Eigen::Vector3d d(z.x - p[i].pose.x, z.y - p[i].pose.y, wrap_near(z_theta - p[i].pose.theta));
    log_likelihoods_[i] = -0.5 * d.dot(r_inverse * d);
    best = std::max(best, log_likelihoods_[i]);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n_; ++i)
    sum += weights_[i] = p[i].weight * std::exp(log_likelihoods_[i] - best);
  if (!(sum > 0.0)) {
    // Every weighted particle underflowed: the prior weights are too uneven to matter; use the
    // likelihood alone (the best particle has exp(0) = 1).
    sum = 0.0;
    for (std::size_t i = 0; i < n_; ++i) sum += weights_[i] = std::exp(log_likelihoods_[i] - best);
  }
  for (std::size_t i = 0; i < n_; ++i) p[i].weight = weights_[i] /= sum;
  const int count = static_cast<int>(n_);
  if (::ilm::effective_sample_size(weights_.data(), count) <
      config_.resample_threshold * static_cast<double>(n_))
    resample(p, rng);
}

void ParticleFusion::resample(FusionParticle* p, FastRng& rng) {
  // Systematic resampling (Probabilistic Robotics Table 4.4) on the normalized weights_.
  const int count = static_cast<int>(n_);
  low_variance_resample(weights_.data(), count, count, rng.uniform01(), indices_.data());
  const double weight = 1.0 / static_cast<double>(n_);
  for (std::size_t i = 0; i < n_; ++i) scratch_[i] = {p[indices_[i]].pose, weight};
  std::copy_n(scratch_.data(), n_, p);
}

void particle_moments(const FusionParticle* p, std::size_t n, Pose2& mean, Eigen::Matrix3d& covariance) {
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x += p[i].weight * p[i].pose.x;
    y += p[i].weight * p[i].pose.y;
    c += p[i].weight * std::cos(p[i].pose.theta);
    s += p[i].weight * std::sin(p[i].pose.theta);
  }
  mean = {x, y, std::atan2(s, c)};  // circular mean of theta
  covariance.setZero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d(p[i].pose.x - x, p[i].pose.y - y, wrap_near(p[i].pose.theta - mean.theta));
    covariance += p[i].weight * d * d.transpose();
  }
}

}  // namespace ilm
