// Motion update and particle distributions of the aMCL (Probabilistic Robotics Table 8.3, line 4:
// x_t ~ p(x_t | u_t, x_{t-1})).
#include <algorithm>
#include <cmath>

#include "ilm/core/amcl/amcl.hpp"

namespace ilm {

Pose2 apply_motion(const Pose2& T_world_body, const Odometry& u, double dt) {
  // Paper, "Filtering": X_{k+1} = X_k + R3(theta_k) U_k dt (the EKF's model, PoseEkf::predict_step).
  const double c = std::cos(T_world_body.theta), s = std::sin(T_world_body.theta);
  return {T_world_body.x + (c * u.v_forward - s * u.v_side) * dt,
          T_world_body.y + (s * u.v_forward + c * u.v_side) * dt,
          wrap_angle(T_world_body.theta + u.yaw_rate * dt)};
}

void Amcl::motion_update(const Odometry& u, double dt) {
  if (!u.is_finite() || !std::isfinite(dt) || dt <= 0.0) return;
  const AmclMotionNoise& n = config_.motion;
  const double forward = u.v_forward * dt, side = u.v_side * dt, turn = u.yaw_rate * dt;  // [m, m, rad]
  const double walked = std::hypot(forward, side);
  // Variances of the body-frame increments: proportional to distance, angle and time (cf. Table 5.6,
  // whose alphas scale the noise with the commanded motion), so the spread is rate-independent.
  const double sigma_translation =
      std::sqrt(n.translation_per_metre * walked + n.translation_per_second * dt);
  const double sigma_rotation = std::sqrt(n.rotation_per_radian * std::abs(turn) +
                                          n.rotation_per_metre * walked + n.rotation_per_second * dt);
  const bool noiseless = sigma_translation == 0.0 && sigma_rotation == 0.0;
  for (AmclParticle& p : particles_) {
    Odometry noisy = u;
    if (!noiseless) {
      noisy.v_forward += sigma_translation * normal_(rng_) / dt;
      noisy.v_side += sigma_translation * normal_(rng_) / dt;
      noisy.yaw_rate += sigma_rotation * normal_(rng_) / dt;
    }
    p.pose = apply_motion(p.pose, noisy, dt);
  }
}

void Amcl::add_odometry(double t, const Odometry& u) {
  predict_to(t);
  odometry_ = u;
  have_odometry_ = true;
}

const AmclEstimate& Amcl::add_frame(double t, const std::vector<Observation>& observations) {
  predict_to(t);
  return measurement_update(t, observations);
}

void Amcl::predict_to(double t) {
  if (have_time_ && have_odometry_ && t > time_) motion_update(odometry_, t - time_);
  if (!have_time_ || t > time_) time_ = t;
  have_time_ = true;
}

Pose2 Amcl::random_pose() {
  // Table 8.3 line 10: "add random pose to X_t", uniform over the field and its border strip.
  const double half_x = field_.field_length / 2.0 + config_.field_margin;
  const double half_y = field_.field_width / 2.0 + config_.field_margin;
  return {(2.0 * unit_(rng_) - 1.0) * half_x, (2.0 * unit_(rng_) - 1.0) * half_y,
          wrap_angle((2.0 * unit_(rng_) - 1.0) * M_PI)};
}

Pose2 Amcl::gaussian_pose(const Pose2& centre) {
  const double sp = config_.initial_position_sigma, sh = config_.initial_heading_sigma;
  return {centre.x + sp * normal_(rng_), centre.y + sp * normal_(rng_),
          wrap_angle(centre.theta + sh * normal_(rng_))};
}

void Amcl::initialize_at_start() {
  // Paper, "Global Localization": the robot starts on a touch line of its own half, facing the
  // field. Half of the particles on each touch line, x uniform over the own half.
  const double half_length = field_.field_length / 2.0, half_width = field_.field_width / 2.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const double side = i % 2 == 0 ? -1.0 : 1.0;  // right (y < 0) or left touch line
    const Pose2 on_line{-half_length * unit_(rng_), side * half_width, -side * M_PI / 2.0};
    particles_[i] = {gaussian_pose(on_line), 1.0 / static_cast<double>(particles_.size())};
  }
  averages_initialized_ = false;
  compute_estimate();
}

void Amcl::initialize_around(const Pose2& T_world_body) {
  for (AmclParticle& p : particles_)
    p = {gaussian_pose(T_world_body), 1.0 / static_cast<double>(particles_.size())};
  averages_initialized_ = false;
  compute_estimate();
}

void Amcl::initialize_uniform() {
  for (AmclParticle& p : particles_) p = {random_pose(), 1.0 / static_cast<double>(particles_.size())};
  averages_initialized_ = false;
  compute_estimate();
}

void Amcl::set_particles(const std::vector<AmclParticle>& particles) {
  const std::size_t n = std::min(particles.size(), particles_.size());
  if (n == 0) return;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) total += particles[i].weight;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    particles_[i] = particles[i % n];
    particles_[i].weight = i < n && total > 0.0 ? particles[i].weight / total : 0.0;
  }
  compute_estimate();
}

}  // namespace ilm
