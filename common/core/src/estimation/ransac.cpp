#include "estimation/ransac.hpp"

#include "estimation/rigid_transform.hpp"

namespace ilm::detail {
namespace {

/// xorshift32: tiny, allocation-free and deterministic across platforms (std distributions are not).
std::uint32_t next_random(std::uint32_t& state) {
  state ^= state << 13;
  state ^= state >> 17;
  state ^= state << 5;
  return state;
}

long long triple_count(int n) {
  return static_cast<long long>(n) * (n - 1) * (n - 2) / 6;
}

}  // namespace

// Each hypothesis is only applied, so it is fitted as a transform (no atan2, no sincos: those were
// most of a triple's time), and its pairs are counted without a branch on each: whether a pair is
// within the threshold is data. Adding 0.0 for an outlier leaves the sum's bits as they were.
int Ransac::score_triple(int a, int b, int c, const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world,
                         const double* weights, int count, double threshold, double& residual_sum,
                         RigidTransform& hypothesis) {
  const Eigen::Vector2d body[3] = {p_body[a], p_body[b], p_body[c]};
  const Eigen::Vector2d world[3] = {p_world[a], p_world[b], p_world[c]};
  const double w[3] = {weights[a], weights[b], weights[c]};
  residual_sum = 0.0;
  if (fit_kabsch_transform(body, world, w, 3, hypothesis) != PoseFitStatus::Ok) return 0;
  int inliers = 0;
  double sum = 0.0;
  for (int i = 0; i < count; ++i) {
    const double r = (hypothesis(p_body[i]) - p_world[i]).norm();
    const int inlier = r < threshold ? 1 : 0;
    const double contribution[2] = {0.0, r};  // indexed, not `inlier ? r : 0.0`: GCC branches on that
    inliers += inlier;
    sum += contribution[inlier];
  }
  residual_sum = sum;
  return inliers;
}

int Ransac::find_inliers(const Eigen::Vector2d* p_body, const Eigen::Vector2d* p_world, const double* weights,
                         int count, const OutlierConfig& config, char* inlier) {
  if (count < 3) return 0;
  int best_inliers = 0;
  double best_residual = 0.0;
  RigidTransform best, hypothesis;
  auto consider = [&](int a, int b, int c) {
    double residual = 0.0;
    const int n =
        score_triple(a, b, c, p_body, p_world, weights, count, config.inlier_threshold, residual, hypothesis);
    if (n > best_inliers || (n == best_inliers && n > 0 && residual < best_residual)) {
      best_inliers = n, best_residual = residual, best = hypothesis;
    }
  };
  if (triple_count(count) <= config.ransac_iterations) {
    for (int a = 0; a < count; ++a)
      for (int b = a + 1; b < count; ++b)
        for (int c = b + 1; c < count; ++c) consider(a, b, c);
  } else {
    std::uint32_t state = config.seed == 0 ? 0x9E3779B9u : config.seed;
    const auto n = static_cast<std::uint32_t>(count);
    for (int k = 0; k < config.ransac_iterations; ++k) {
      const int a = static_cast<int>(next_random(state) % n);
      int b = static_cast<int>(next_random(state) % (n - 1));
      int c = static_cast<int>(next_random(state) % (n - 2));
      // Map (b, c) onto distinct indices different from a: a standard way to draw without repeats.
      if (b >= a) ++b;
      const int lo = a < b ? a : b, hi = a < b ? b : a;
      if (c >= lo) ++c;
      if (c >= hi) ++c;
      consider(a, b, c);
    }
  }
  if (best_inliers == 0) return 0;
  for (int i = 0; i < count; ++i)
    inlier[i] = (best(p_body[i]) - p_world[i]).norm() < config.inlier_threshold ? 1 : 0;
  return best_inliers;
}

}  // namespace ilm::detail
