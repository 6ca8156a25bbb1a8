#pragma once
// Odometry/pose fusion with a particle filter (paper, "Filtering": "Two commonly used filters are
// [the] EKF and [the] Particle Filter"; the team used a particle filter at RoboCup 2024), the
// alternative to EkfFusion behind the same PoseFusion interface. State (x, y, theta), N
// weighted particles:
//   - motion update: every particle follows the paper's model X + R3(theta) U dt with its own
//     Gaussian noise of the EKF's densities (variance q dt per axis), so the two filters share one
//     model and the cloud spreads as the EKF's covariance grows;
//   - measurement update from a pose estimate z with covariance R: w_i *= exp(-d_i^T R^-1 d_i / 2),
//     d_i = z - x_i with the angle wrapped;
//   - systematic (low-variance) resampling (Probabilistic Robotics Table 4.4) when the effective
//     sample size 1 / sum(w^2) drops below resample_threshold * N;
//   - Mahalanobis gating of z against the cloud's weighted mean and covariance plus R, and a reset
//     to N(z, R) after reset_after_rejections gated estimates in a row (the EKF fusion's rule);
//   - time without odometry (PoseFusion's contract) spreads every particle by its own draw of the
//     unknown motion's variance; a cloud that is then far wider than an estimate (5 sigma on some
//     axis) is not weighed by it (a few particles would take all the weight) but redrawn from the
//     Gaussian posterior of its moments and the estimate, the EKF's correction.
// pose() is the weighted mean (circular mean of theta), covariance() the weighted covariance.
//
// Delayed estimates: the same bounded, time-ordered history of events as EkfFusion
// (FusionHistory and its FusionHistoryConfig: window, capacity, odometry checks, rebase), with
// after every event the particle set and the random generator's state. A late estimate rolls back to the
// particles of its stamp, is weighed there and the later odometry is replayed, drawing the same random
// numbers that a filter fed in stamp order draws: the result is that filter's, exactly, and gating, the
// rejection counter and TooOld behave as in EkfFusion. Shifting the estimate forward by the
// odometry integrated since its stamp would need no particle history, but it is an approximation:
// R has to be inflated by the odometry noise of the interval (linearized), and each particle is
// judged by where it is now rather than where it was at the stamp, so the result depends on the
// delay. The cost is memory, (capacity + 1) * N * 32 bytes (3.3 MB for the service's 2 s window and
// 200 particles), allocated once at construction, and time: a late estimate re-predicts every later
// odometry sample (N particles each).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ilm/core/fusion/fusion_history.hpp"
#include "ilm/core/fusion/pose_fusion.hpp"
#include "ilm/core/model/fast_rng.hpp"

namespace ilm {

struct ParticleFusionConfig {
  int particles = 200;     ///< N; the paper's aMCL used 200
  std::uint32_t seed = 1;  ///< fixed seed: a run always repeats
  /// Motion noise as in EkfConfig: variance added per second of prediction. The defaults match the
  /// paper's simulated odometry (+-0.02 m, +-0.02 rad every 10 ms).
  double position_noise_density = 0.015;  ///< [m^2/s] per axis
  double heading_noise_density = 0.015;   ///< [rad^2/s]
  double max_prediction_step = 0.5;       ///< [s] longer gaps are split so the model stays accurate
  /// Resample when the effective sample size falls below this fraction of N. In (0, 1].
  double resample_threshold = 0.5;
  /// Chi-square gate on the estimate's Mahalanobis distance to the cloud (3 dof, 0.999 quantile);
  /// 0 disables gating.
  double mahalanobis_gate = 16.27;
  /// After this many gated estimates in a row the next one resets the cloud (0 = never).
  int reset_after_rejections = 10;

  /// The first problem found: {field name, reason}; nullopt when the config is usable.
  std::optional<std::pair<std::string, std::string>> check() const;
  /// Throws std::invalid_argument("ParticleFusionConfig.<field> <reason>") (while configuring only).
  void validate() const;
};

struct FusionParticle {
  Pose2 pose;           ///< T_world_body
  double weight = 0.0;  ///< normalized over the set
};

class ParticleFusion final : public PoseFusion, private FusionHistory::Filter {
 public:
  /// Throws std::invalid_argument for an invalid config. Allocates every buffer.
  explicit ParticleFusion(const ParticleFusionConfig& config = {}, const FusionHistoryConfig& history = {});

  FusionOutcome add_odometry(double t, const Odometry& odometry) override;
  FusionOutcome add_estimate(double t, const Pose2& z, const Eigen::Matrix3d& r) override;
  FusionOutcome restore(double t, const Pose2& pose, const Eigen::Matrix3d& covariance) override;
  void reset(const Pose2& pose, const Eigen::Matrix3d& covariance, double t) override;

  bool initialized() const override { return current().initialized; }
  const Pose2& pose() const override { return pose_; }
  const Eigen::Matrix3d& covariance() const override { return covariance_; }
  /// [s] the time pose() refers to: the stamp of the newest odometry sample or applied estimate
  /// (a gated estimate stamped after all odometry does not move it); -inf before any event.
  double time() const override { return current().time; }

  std::size_t buffered() const { return history_.size(); }
  /// Events re-processed by the last add_* call (1 when the event was the newest).
  std::size_t last_replayed() const { return history_.last_replayed(); }
  /// The particles of the newest state (N of them; meaningless before initialized()).
  const FusionParticle* particles() const { return slot(history_.newest_slot()); }
  int particle_count() const { return config_.particles; }
  /// 1 / sum(w^2) of the newest state.
  double effective_sample_size() const;
  const ParticleFusionConfig& config() const { return config_; }

 private:
  /// The filter state after an event, one per history slot; the particles are in pool_.
  struct State {
    bool initialized = false;
    int consecutive_rejections = 0;
    FastRng rng;  ///< the generator as it is after this event
    /// [s] time the particles refer to: this event's stamp, or the previous state's when the event
    /// left the particles alone (a gated estimate does not split the odometry interval).
    double time = -std::numeric_limits<double>::infinity();
  };

  const State& current() const { return states_[history_.newest_slot()]; }
  /// The N particles of the state in history slot `index`: pool_[index * N, (index + 1) * N).
  FusionParticle* slot(std::size_t index) { return pool_.data() + index * n_; }
  const FusionParticle* slot(std::size_t index) const { return pool_.data() + index * n_; }
  /// The state `before` with its particles, copied into slot `after`.
  void copy_state(std::size_t before, std::size_t after);
  // FusionHistory::Filter
  FusionOutcome step(const FusionEvent& event, const Odometry* velocity, double held_until, double t_before,
                     std::size_t before, std::size_t after) override;
  void rebased(std::size_t slot, double t, double unknown_seconds) override;
  FusionOutcome apply(const FusionEvent& event, const Odometry* velocity, double held_until, State& state,
                      FusionParticle* p);
  FusionOutcome correct(const FusionEvent& event, State& state, FusionParticle* p);
  void update_moments();

  // The filter steps (particle_fusion_filter.cpp), on the N particles at p.
  void predict(FusionParticle* p, FastRng& rng, const Odometry& u, double dt) const;
  /// Moves every particle by its own draw of N(0, diag(variance)), the draws' weighted mean taken
  /// out: unknown motion (no odometry).
  void spread(FusionParticle* p, FastRng& rng, const Eigen::Vector3d& variance);
  void scatter(FusionParticle* p, FastRng& rng, const Pose2& centre, const Eigen::Matrix3d& covariance);
  void weigh(FusionParticle* p, FastRng& rng, const Pose2& z, const Eigen::Matrix3d& r_inverse);
  void resample(FusionParticle* p, FastRng& rng);

  ParticleFusionConfig config_;
  FusionHistoryConfig history_config_;
  std::size_t n_ = 0;  ///< particles per set
  FusionHistory history_;
  std::vector<State> states_;         ///< by history slot
  std::vector<FusionParticle> pool_;  ///< one particle set per history slot
  // Scratch of the filter steps.
  std::vector<double> weights_, log_likelihoods_;
  std::vector<int> indices_;
  std::vector<FusionParticle> scratch_;
  // Moments of the newest state.
  Pose2 pose_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
};

/// Weighted mean (circular mean of theta) and weighted covariance (angle deviations wrapped around
/// the mean) of n particles whose weights sum to 1.
void particle_moments(const FusionParticle* particles, std::size_t n, Pose2& mean,
                      Eigen::Matrix3d& covariance);

}  // namespace ilm
