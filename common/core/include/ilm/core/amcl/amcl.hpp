#pragma once
// Augmented Monte Carlo localization (aMCL) on the field's landmarks: the baseline the paper
// compares ILM with (paper, "Field Test": aMCL after Kim and Min, 200 particles). The filter is
// Probabilistic Robotics (Thrun, Burgard, Fox) Table 8.3:
//   - motion update: sample the paper's odometry model (v_forward, v_side, yaw rate over dt) with
//     noise (cf. Table 5.6, sample_motion_model_velocity);
//   - measurement update: each observed landmark (body frame) is associated with the nearest map
//     landmark of the same type as seen from the particle; Gaussian in x/y plus a floor, so one
//     false detection does not zero a particle (Table 6.4's "z_rand" term);
//   - low-variance resampling (Table 4.4), only when the effective sample size drops;
//   - short- and long-term averages of the likelihood (w_fast, w_slow) inject random particles over
//     the whole field when the fit drops (a kidnapped robot).
// The estimate is the weighted mean of the heaviest particle cluster, so a cloud split over the
// field's two point-symmetric halves is reported as Ambiguous, never averaged into the centre.
// Buffers are sized at construction: an update allocates nothing.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/field_map.hpp"

namespace ilm {

/// Motion noise of the particle motion update. Variances grow linearly with the distance walked,
/// the angle turned and the time elapsed, so the spread does not depend on the odometry rate.
struct AmclMotionNoise {
  double translation_per_metre = 0.01;  ///< [m^2/m] variance per metre walked, each body axis
  double rotation_per_radian = 0.01;    ///< [rad^2/rad] heading variance per radian turned
  double rotation_per_metre = 0.005;    ///< [rad^2/m] heading variance per metre walked
  /// Random walk while standing or walking [m^2/s] per axis and [rad^2/s]: the paper's simulated
  /// odometry (uniform +-0.02 m and +-0.02 rad every 10 ms) has 0.013; the EKF uses 0.015.
  double translation_per_second = 0.015;
  double rotation_per_second = 0.015;
};

struct AmclConfig {
  int particles = 200;     ///< M; the paper's aMCL used 200
  std::uint32_t seed = 1;  ///< fixed seed: a run always repeats
  AmclMotionNoise motion;
  double measurement_sigma = 0.35;  ///< [m] per axis; uniform +-0.5 m detection noise has 0.29
  /// Floor added to each observation's likelihood exp(-d^2 / 2 sigma^2) (in (0, 1]): a false or
  /// misclassified detection scales a particle's weight by about this instead of zeroing it.
  double likelihood_floor = 0.05;
  /// Resample when the effective sample size 1 / sum(w^2) falls below this fraction of M, or when
  /// random particles are due (Table 8.3 resamples every step; this keeps diversity). In (0, 1].
  double resample_threshold = 0.5;
  /// Averaging rates of the likelihood, 0 < alpha_slow << alpha_fast <= 1 (Table 8.3). Random
  /// particles are injected with probability max(0, 1 - w_fast / w_slow).
  double alpha_slow = 0.001;
  double alpha_fast = 0.1;
  double field_margin = 0.5;                ///< [m] random particles cover the field plus this border
  double initial_position_sigma = 0.3;      ///< [m] spread of an initial distribution
  double initial_heading_sigma = 0.2;       ///< [rad]
  double cluster_cell_size = 0.5;           ///< [m] grid cell of the particle clustering
  int cluster_heading_bins = 12;            ///< heading cells over 2 pi of the clustering grid
  double significant_cluster_weight = 0.2;  ///< a cluster with this much weight is a hypothesis
  double converged_cluster_weight = 0.5;    ///< below this the best cluster gives Uncertain

  /// The first problem found: {field name, reason}; nullopt when the config is usable.
  std::optional<std::pair<std::string, std::string>> check() const;
  /// Throws std::invalid_argument("AmclConfig.<field> <reason>") (while configuring only).
  void validate() const;
};

enum class AmclStatus {
  Ok,            ///< one cluster holds at least converged_cluster_weight
  Ambiguous,     ///< two or more clusters hold significant_cluster_weight each (e.g. mirrored halves)
  Uncertain,     ///< no cluster dominates (after a start or a kidnapping)
  InvalidInput,  ///< a non-finite or unknown-type observation: the frame was not used
};
/// "ok", "ambiguous", "uncertain", "invalid_input".
std::string_view to_string(AmclStatus status);

struct AmclParticle {
  Pose2 pose;           ///< T_world_body
  double weight = 0.0;  ///< normalized over the set
};

/// What an update returns (no exceptions on the hot path).
struct AmclEstimate {
  AmclStatus status = AmclStatus::Uncertain;
  Pose2 pose;  ///< T_world_body: weighted mean of the heaviest cluster (circular mean of theta)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< of that cluster (x, y, theta)
  int clusters = 0;                  ///< clusters holding at least significant_cluster_weight
  double best_cluster_weight = 0.0;  ///< in [0, 1]
  double second_cluster_weight = 0.0;
  double time = 0.0;                   ///< [s] of the last update
  int observations_used = 0;           ///< landmarks of the last frame that entered the weights
  double effective_sample_size = 0.0;  ///< 1 / sum(w^2) after the measurement update
  bool resampled = false;
  int injected = 0;                   ///< random particles drawn in the last resampling
  double w_slow = 0.0, w_fast = 0.0;  ///< likelihood averages (Table 8.3)
};

/// The paper's discrete motion model without noise ("Filtering"): X + R3(theta) U dt.
Pose2 apply_motion(const Pose2& T_world_body, const Odometry& u, double dt);

/// 1 / sum(w_i^2) of normalized weights.
double effective_sample_size(const double* weights, int n);

/// Low-variance resampling (Probabilistic Robotics Table 4.4): `count` indices into the `n`
/// normalized `weights`, from one random offset r01 in [0, 1). Particle i is drawn floor(count w_i)
/// or ceil(count w_i) times.
void low_variance_resample(const double* weights, int n, int count, double r01, int* out_indices);

class Amcl {
 public:
  /// Throws std::invalid_argument for an invalid config. Starts with the start distribution.
  Amcl(const FieldMap& map, const AmclConfig& config = {});

  /// Particles on both touch lines of the own half (x in [-L/2, 0]), facing into the field
  /// (paper, "Global Localization": the rules' start poses).
  void initialize_at_start();
  /// Particles around `T_world_body` with the configured spreads.
  void initialize_around(const Pose2& T_world_body);
  /// Particles uniform over the field and its margin, any heading.
  void initialize_uniform();
  /// Replaces the set (tests); weights are normalized. Extra particles beyond M are ignored.
  void set_particles(const std::vector<AmclParticle>& particles);

  /// Motion update with odometry held for dt [s].
  void motion_update(const Odometry& u, double dt);
  /// Measurement update, injection and resampling for a frame observed at t [s]; the estimate.
  const AmclEstimate& measurement_update(double t, const Observation* observations, int count);
  const AmclEstimate& measurement_update(double t, const std::vector<Observation>& observations) {
    return measurement_update(t, observations.data(), static_cast<int>(observations.size()));
  }

  /// Log-style driving: odometry measured at t holds until the next sample (zero-order hold);
  /// frames and odometry in time order.
  void add_odometry(double t, const Odometry& u);
  const AmclEstimate& add_frame(double t, const std::vector<Observation>& observations);

  const AmclEstimate& estimate() const { return estimate_; }
  const std::vector<AmclParticle>& particles() const { return particles_; }
  const AmclConfig& config() const { return config_; }

 private:
  struct Cluster {
    double weight, sum_x, sum_y, sum_cos, sum_sin;
  };
  Pose2 random_pose();
  Pose2 gaussian_pose(const Pose2& centre);
  double frame_likelihood(const Pose2& T_world_body, const Observation* observations, int count,
                          double& per_observation) const;
  bool weigh(const Observation* observations, int count, double& mean_likelihood);
  void update_averages(double mean_likelihood);
  void resample();
  void compute_estimate();
  int cell_of(const Pose2& pose) const;
  int label_clusters();
  void predict_to(double t);

  AmclConfig config_;
  FieldDimensions field_;
  std::vector<Eigen::Vector2d> landmarks_by_type_[kLandmarkTypeCount];  // p_world per type
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::vector<AmclParticle> particles_, scratch_;
  std::vector<double> weights_;
  std::vector<int> indices_;
  // Clustering grid (x, y, heading cells) and its scratch.
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<int> cell_label_, particle_cell_, particle_cluster_, stack_;
  std::vector<Cluster> clusters_;
  AmclEstimate estimate_;
  bool averages_initialized_ = false;
  bool have_odometry_ = false;
  Odometry odometry_;
  double time_ = 0.0;  ///< [s] time the particles refer to (log-style driving)
  bool have_time_ = false;
};

}  // namespace ilm
