#include "ilm/core/tracking/global_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ilm {
namespace {

IlmConfig with_iterations(IlmConfig config, int iterations) {
  config.max_iterations = std::max(config.max_iterations, iterations);
  return config;
}

std::vector<Pose2> make_start_hypotheses(const FieldDimensions& d, const GlobalLocalizerConfig& config) {
  std::vector<Pose2> poses;
  for (const double offset : config.start_heading_offsets)
    for (const double f : config.start_x_fractions) {
      const double x = -f * d.field_length / 2.0;
      poses.push_back({x, d.field_width / 2.0, wrap_angle(-M_PI / 2.0 + offset)});  // left touch line
      poses.push_back({x, -d.field_width / 2.0, wrap_angle(M_PI / 2.0 + offset)});  // right touch line
    }
  return poses;
}

std::vector<Pose2> make_grid(const FieldDimensions& d, double spacing, int headings) {
  std::vector<Pose2> poses;
  const int nx = std::max(1, static_cast<int>(std::floor(d.field_length / spacing)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor(d.field_width / spacing)) + 1);
  // Centre the grid on the field so it is itself symmetric.
  const double x0 = -(nx - 1) * spacing / 2.0, y0 = -(ny - 1) * spacing / 2.0;
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int h = 0; h < headings; ++h)
        poses.push_back({x0 + ix * spacing, y0 + iy * spacing, wrap_angle(2.0 * M_PI * h / headings)});
  return poses;
}

/// Mean cost with every unmatched observation charged `unmatched_cost`: a fit that explains more
/// observations ranks higher than one that explains a few very well.
double rank_score(const SolveResult& r, int observation_count, double unmatched_cost) {
  const int unmatched = std::max(0, observation_count - r.duplicates_merged - r.inliers);
  const int total = r.inliers + unmatched;
  return total > 0 ? (r.mean_error * r.inliers + unmatched_cost * unmatched) / total : 0.0;
}

}  // namespace

GlobalLocalizer::GlobalLocalizer(const FieldMap& map, const IlmConfig& solver_config,
                                 const GlobalLocalizerConfig& config)
    : solver_(map, with_iterations(solver_config, config.grid_max_iterations)),
      config_(config),
      start_hypotheses_(make_start_hypotheses(map.dimensions(), config)),
      grid_hypotheses_(make_grid(map.dimensions(), config.grid_spacing, std::max(1, config.grid_headings))) {
  scratch_.matches.reserve(static_cast<std::size_t>(solver_config.max_observations));
}

bool GlobalLocalizer::acceptable(const SolveResult& r, bool own_half_only,
                                 int min_landmarks_exclusive) const {
  return r.ok() && r.inliers > min_landmarks_exclusive && r.mean_error < config_.max_mean_error &&
         (!own_half_only || r.pose.x <= config_.start_max_x);
}

GlobalLocalizerResult GlobalLocalizer::localize_at_start(const std::vector<Observation>& observations) {
  return localize(observations, start_hypotheses_, /*own_half_only=*/true);
}

GlobalLocalizerResult GlobalLocalizer::localize_anywhere(const std::vector<Observation>& observations) {
  return localize(observations, grid_hypotheses_);
}

GlobalLocalizerResult GlobalLocalizer::localize_anywhere(const std::vector<Observation>& observations,
                                                         int min_landmarks_exclusive) {
  return localize(observations, grid_hypotheses_, false, min_landmarks_exclusive);
}

GlobalLocalizerResult GlobalLocalizer::localize(const std::vector<Observation>& observations,
                                                const std::vector<Pose2>& hypotheses, bool own_half_only) {
  return localize(observations, hypotheses, own_half_only, config_.min_landmarks_exclusive);
}

GlobalLocalizerResult GlobalLocalizer::localize(const std::vector<Observation>& observations,
                                                const std::vector<Pose2>& hypotheses, bool own_half_only,
                                                int min_landmarks_exclusive) {
  GlobalLocalizerResult out;
  const int n = static_cast<int>(observations.size());
  const double unmatched_cost = solver_.config().max_match_distance > 0.0
                                    ? solver_.config().max_match_distance
                                    : solver_.config().unmatched_cost;
  std::vector<Candidate> accepted;
  double best_score = std::numeric_limits<double>::infinity();
  for (const Pose2& hypothesis : hypotheses) {
    solver_.solve(observations.data(), n, hypothesis, scratch_);
    ++out.hypotheses_tried;
    if (scratch_.status == SolveStatus::InvalidInput || scratch_.status == SolveStatus::TooManyLandmarks) {
      out.status = scratch_.status;  // a frame error: every hypothesis would say the same
      out.best = scratch_;
      return out;
    }
    if (!acceptable(scratch_, own_half_only, min_landmarks_exclusive)) {
      if (out.candidates.empty() && accepted.empty()) out.best = scratch_;
      continue;
    }
    const Candidate c{scratch_.pose, scratch_.mean_error, scratch_.inliers,
                      rank_score(scratch_, n, unmatched_cost)};
    if (c.score < best_score) best_score = c.score, out.best = scratch_;
    accepted.push_back(c);
  }
  if (accepted.empty()) {
    out.status = out.best.status == SolveStatus::Ok ? SolveStatus::NotLocalized : out.best.status;
    if (out.status == SolveStatus::HighError || out.status == SolveStatus::TooFewLandmarks ||
        out.status == SolveStatus::DegenerateGeometry)
      out.status = SolveStatus::NotLocalized;
    return out;
  }
  // Stable: among equal scores (a pose and its mirror tie exactly on a symmetric field) the first
  // hypothesis stays first, and out.best is that one's solution: candidates.front() is out.best.
  std::stable_sort(accepted.begin(), accepted.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  // Keep distinct poses that fit (nearly) as well as the best.
  for (const Candidate& c : accepted) {
    if (c.score > best_score + config_.ambiguity_margin) break;
    const bool distinct = std::none_of(out.candidates.begin(), out.candidates.end(), [&](const Candidate& k) {
      return position_distance(k.pose, c.pose) < config_.distinct_distance &&
             heading_distance(k.pose, c.pose) < config_.distinct_heading;
    });
    if (distinct) out.candidates.push_back(c);
  }
  out.status = out.candidates.size() > 1 ? SolveStatus::Ambiguous : SolveStatus::Ok;
  return out;
}

}  // namespace ilm
