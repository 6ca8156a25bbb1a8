// The aMCL's estimate: connected components of occupied cells of a coarse (x, y, heading) grid, as
// ROS amcl clusters its k-d tree, and the weighted mean of the heaviest component. A cloud split
// over the field's two point-symmetric halves gives two components (Ambiguous), never their average
// at the centre spot.
#include <algorithm>
#include <cmath>

#include "ilm/core/amcl/amcl.hpp"

namespace ilm {
namespace {

constexpr int kEmpty = -2;      // cell holds no particle
constexpr int kUnlabeled = -1;  // cell holds particles, component not yet known

}  // namespace

int Amcl::cell_of(const Pose2& pose) const {
  const double cell = config_.cluster_cell_size;
  const double origin_x = -0.5 * cell * grid_nx_, origin_y = -0.5 * cell * grid_ny_;
  const int ix = std::clamp(static_cast<int>(std::floor((pose.x - origin_x) / cell)), 0, grid_nx_ - 1);
  const int iy = std::clamp(static_cast<int>(std::floor((pose.y - origin_y) / cell)), 0, grid_ny_ - 1);
  const int nh = config_.cluster_heading_bins;
  const double turns = (wrap_angle(pose.theta) + M_PI) / (2.0 * M_PI);  // [0, 1]
  const int ih = std::clamp(static_cast<int>(turns * nh), 0, nh - 1);
  return (ix * grid_ny_ + iy) * nh + ih;
}

int Amcl::label_clusters() {
  const int m = static_cast<int>(particles_.size()), nh = config_.cluster_heading_bins;
  for (int i = 0; i < m; ++i) cell_label_[particle_cell_[i] = cell_of(particles_[i].pose)] = kUnlabeled;
  int count = 0;
  for (int i = 0; i < m; ++i) {
    if (cell_label_[particle_cell_[i]] != kUnlabeled) continue;
    // Flood fill over the 26 neighbours; x and y are bounded, the heading wraps around.
    stack_.clear();
    stack_.push_back(particle_cell_[i]);
    cell_label_[particle_cell_[i]] = count;
    while (!stack_.empty()) {
      const int c = stack_.back();
      stack_.pop_back();
      const int ih = c % nh, iy = (c / nh) % grid_ny_, ix = c / nh / grid_ny_;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dh = -1; dh <= 1; ++dh) {
            const int jx = ix + dx, jy = iy + dy, jh = (ih + dh + nh) % nh;
            if (jx < 0 || jx >= grid_nx_ || jy < 0 || jy >= grid_ny_) continue;
            const int n = (jx * grid_ny_ + jy) * nh + jh;
            if (cell_label_[n] != kUnlabeled) continue;
            cell_label_[n] = count;
            stack_.push_back(n);
          }
    }
    ++count;
  }
  for (int i = 0; i < m; ++i) particle_cluster_[i] = cell_label_[particle_cell_[i]];
  for (int i = 0; i < m; ++i) cell_label_[particle_cell_[i]] = kEmpty;
  return count;
}

void Amcl::compute_estimate() {
  const int m = static_cast<int>(particles_.size());
  double total = 0.0;
  for (const AmclParticle& p : particles_) total += p.weight;
  const auto weight = [&](int i) { return total > 0.0 ? particles_[i].weight / total : 1.0 / m; };
  clusters_.assign(static_cast<std::size_t>(label_clusters()), Cluster{0.0, 0.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < m; ++i) {
    Cluster& c = clusters_[static_cast<std::size_t>(particle_cluster_[i])];
    const double w = weight(i);
    const Pose2& p = particles_[i].pose;
    c.weight += w;
    c.sum_x += w * p.x;
    c.sum_y += w * p.y;
    c.sum_cos += w * std::cos(p.theta);
    c.sum_sin += w * std::sin(p.theta);
  }
  int best = 0, second = -1;
  for (int k = 1; k < static_cast<int>(clusters_.size()); ++k) {
    if (clusters_[k].weight > clusters_[best].weight) {
      second = best;
      best = k;
    } else if (second < 0 || clusters_[k].weight > clusters_[second].weight) {
      second = k;
    }
  }
  const Cluster& b = clusters_[static_cast<std::size_t>(best)];
  const double wb = b.weight > 0.0 ? b.weight : 1.0;
  // Weighted mean of the cluster, circular mean for the heading.
  estimate_.pose = {b.sum_x / wb, b.sum_y / wb, std::atan2(b.sum_sin, b.sum_cos)};
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i = 0; i < m; ++i) {
    if (particle_cluster_[i] != best) continue;
    const Pose2& p = particles_[i].pose;
    const Eigen::Vector3d d(p.x - estimate_.pose.x, p.y - estimate_.pose.y,
                            wrap_angle(p.theta - estimate_.pose.theta));
    covariance += (weight(i) / wb) * d * d.transpose();
  }
  estimate_.covariance = covariance;
  estimate_.best_cluster_weight = b.weight;
  estimate_.second_cluster_weight = second >= 0 ? clusters_[static_cast<std::size_t>(second)].weight : 0.0;
  estimate_.clusters = 0;
  for (const Cluster& c : clusters_) estimate_.clusters += c.weight >= config_.significant_cluster_weight;
  estimate_.status = estimate_.clusters >= 2 ? AmclStatus::Ambiguous
                     : estimate_.best_cluster_weight < config_.converged_cluster_weight
                         ? AmclStatus::Uncertain
                         : AmclStatus::Ok;
}

}  // namespace ilm
