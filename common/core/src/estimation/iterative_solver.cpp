#include "ilm/core/estimation/iterative_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "assignment/association.hpp"
#include "estimation/ransac.hpp"
#include "estimation/rigid_transform.hpp"

namespace ilm {
namespace {

/// Outcome of one run of Algorithm 1 with one matching mode.
struct Run {
  SolveStatus status = SolveStatus::TooFewLandmarks;
  Pose2 pose;
  int iterations = 0;
  double score = std::numeric_limits<double>::infinity();  ///< [m] mean cost, unmatched charged
  bool outliers_dropped = false;
  // The run ended because keeps_matching() showed, at the final pose, that every observation holds
  // the strictly nearest landmark of those it may be matched with (its type's, for typed matching).
  bool ended_nearest = false;
};

SolveStatus status_of(PoseFitStatus fit) {
  switch (fit) {
    case PoseFitStatus::Ok:
      return SolveStatus::Ok;
    case PoseFitStatus::TooFewPoints:
      return SolveStatus::TooFewLandmarks;
    case PoseFitStatus::Degenerate:
      return SolveStatus::DegenerateGeometry;
    case PoseFitStatus::InvalidInput:
      return SolveStatus::InvalidInput;
  }
  return SolveStatus::InvalidInput;
}

}  // namespace

struct IterativeSolver::Impl {
  Impl(const FieldMap& field_map, const IlmConfig& cfg)
      : map(field_map), config(cfg), associator(field_map, cfg.max_observations) {
    const auto capacity = static_cast<std::size_t>(std::max(cfg.max_observations, 1));
    frame.resize(capacity);
    frame_source.resize(capacity);
    types.resize(capacity);
    slots_per_type = capacity;
    slots_of_type.resize(capacity * kLandmarkTypeCount);
    p_world_guess.resize(capacity);
    landmark_of.resize(capacity);
    previous_landmark_of.resize(capacity);
    separate_landmark_of.resize(capacity);
    identical_landmark_of.resize(capacity);
    pair_body.resize(capacity);
    pair_world.resize(capacity);
    pair_weight.resize(capacity);
    pair_observation.resize(capacity);
    inlier.resize(capacity);
    residual_sq_of.resize(capacity);
    pair_residual_sq.resize(capacity);
  }

  SolveStatus prepare_frame(const Observation* observations, int count, int& merged);
  Run run(MatchingMode mode, const Pose2& guess);
  void place_frame(const Pose2& pose);
  void associate_placed(MatchingMode mode, double gate);
  void associate(const Pose2& pose, MatchingMode mode, double gate);
  int gather_pairs(const int* matched);
  double point_weight(const Observation& o) const;
  PoseFit estimate(int pairs);
  double score(const Pose2& pose, const int* matched);
  bool has_residuals_for(const Pose2& pose, const int* matched) const;
  bool drop_outliers(Pose2& pose, MatchingMode mode, std::vector<int>& matched);
  Run run_and_refine(MatchingMode mode, const Pose2& guess, std::vector<int>& matched);
  bool typed_result_is_consistent(const Run& typed);
  void finish(const Pose2& pose, const std::vector<int>& matched, SolveResult& out);
  const detail::RigidTransform& transform_of(const Pose2& pose);

  FieldMap map;
  IlmConfig config;
  detail::Associator associator;
  detail::Ransac ransac;
  int frame_size = 0;
  // Per-frame scratch, sized once for config.max_observations (no allocation per frame).
  std::vector<Observation> frame;  // deduplicated observations
  std::vector<int> frame_source;   // their index in the caller's array
  bool merged_any = false;         // a duplicate was merged: frame_source may be out of order
  // prepare_frame(): per type, the frame slots holding that type, slots_per_type apart.
  std::vector<int> slots_of_type;
  std::size_t slots_per_type = 0;
  std::vector<LandmarkType> types;
  std::vector<Eigen::Vector2d> p_world_guess;
  Pose2 placed_pose{std::nan(""), 0.0, 0.0};  // what p_world_guess holds the frame at (NaN: nothing)
  std::vector<int> landmark_of, previous_landmark_of;
  std::vector<int> separate_landmark_of, identical_landmark_of;  // each run's final matching
  std::vector<Eigen::Vector2d> pair_body, pair_world;
  std::vector<double> pair_weight;
  std::vector<int> pair_observation;
  std::vector<char> inlier;
  // score()'s squared residual of each matched observation, for the pose and the matching buffer
  // it scored: outlier dropping and finish() ask about the same ones right after and read them
  // back instead of transforming again. A buffer changed since (drop_outliers) is forgotten.
  std::vector<double> residual_sq_of;
  // And over the matched observations, in observation order: their count, the sum of their
  // residuals and the largest (outlier dropping's test, from score()'s own square roots).
  int residuals_count = 0;
  double residuals_sum = 0.0, residuals_worst = 0.0;
  Pose2 residuals_pose{std::nan(""), 0.0, 0.0};
  const int* residuals_matching = nullptr;
  std::vector<double> pair_residual_sq;  // finish(): per gathered pair
  // The last pose transform_of() was asked for, or the last Kabsch fit's (estimate()): a run's
  // final pose is transformed by its last association, the score, the consistency check, outlier
  // dropping and finish().
  Pose2 transform_pose{std::nan(""), 0.0, 0.0};
  detail::RigidTransform transform{transform_pose};
};

// One cos/sin per pose rather than one per step that uses it (a tenth of the frame time before).
// The reference is to the one cached transform: a later call with another pose changes what it
// refers to, so hold it only while no other pose is transformed (associate() calls this too).
const detail::RigidTransform& IterativeSolver::Impl::transform_of(const Pose2& pose) {
  if (!(pose.x == transform_pose.x && pose.y == transform_pose.y && pose.theta == transform_pose.theta)) {
    transform_pose = pose;
    transform = detail::RigidTransform(pose);
  }
  return transform;
}

SolveStatus IterativeSolver::Impl::prepare_frame(const Observation* observations, int count, int& merged) {
  merged = 0;
  frame_size = 0;
  placed_pose.x = std::nan("");  // a new frame: p_world_guess is stale
  merged_any = false;
  if (count < 0 || (count > 0 && observations == nullptr)) return SolveStatus::InvalidInput;
  if (count > config.max_observations) return SolveStatus::TooManyLandmarks;
  // One branch per observation, not one per test: these are never true in a sane frame.
  const double max_distance_sq = config.max_observation_distance * config.max_observation_distance;
  for (int i = 0; i < count; ++i) {
    const Observation& o = observations[i];
    const unsigned bad =
        static_cast<unsigned>(!is_valid(o.type)) | static_cast<unsigned>(!o.p_body.allFinite()) |
        static_cast<unsigned>(!std::isfinite(o.confidence)) | static_cast<unsigned>(o.confidence < 0.0) |
        static_cast<unsigned>(o.p_body.squaredNorm() > max_distance_sq) |
        static_cast<unsigned>(!o.covariance.allFinite());
    if (bad) return SolveStatus::InvalidInput;
  }
  // A detector may report one landmark twice (no NMS, or two cameras): fold same-type detections
  // closer than duplicate_radius into the more confident one, or the one-to-one matching would
  // force the copy onto a wrong landmark.
  const double radius_sq = config.duplicate_radius * config.duplicate_radius;
  std::array<int, kLandmarkTypeCount> kept_of_type{};
  for (int i = 0; i < count; ++i) {
    const Observation& o = observations[i];
    const int type = static_cast<int>(o.type);
    int* const same_type = slots_of_type.data() + static_cast<std::size_t>(type) * slots_per_type;
    // The first detection of its type kept so far within the radius (the slots are in frame
    // order). Only the same type's slots are compared, and with no branch on the pair: whether two
    // detections are that close is data, and a mispredicted branch costs more than the few pairs an
    // early exit saves.
    int duplicate_of = -1;
    for (int m = kept_of_type[type] - 1; m >= 0; --m) {
      const int k = same_type[m];
      duplicate_of = (frame[k].p_body - o.p_body).squaredNorm() < radius_sq ? k : duplicate_of;
    }
    if (duplicate_of >= 0) {
      ++merged;
      merged_any = true;
      if (o.confidence > frame[duplicate_of].confidence)
        frame[duplicate_of] = o, frame_source[duplicate_of] = i;
      continue;
    }
    frame[frame_size] = o;
    frame_source[frame_size] = i;
    types[frame_size] = o.type;
    same_type[kept_of_type[type]++] = frame_size;
    ++frame_size;
  }
  associator.set_frame_types(types.data(), frame_size);
  return frame_size < std::max(config.min_landmarks, 2) ? SolveStatus::TooFewLandmarks : SolveStatus::Ok;
}

// p_world_guess = the frame's observations in the world at `pose`. Already so when the frame was
// last placed at this pose: the typed run's last step places its final pose, and the consistency
// check asks for the same one.
void IterativeSolver::Impl::place_frame(const Pose2& pose) {
  if (pose.x == placed_pose.x && pose.y == placed_pose.y && pose.theta == placed_pose.theta) return;
  const detail::RigidTransform& to_world = transform_of(pose);
  for (int i = 0; i < frame_size; ++i) p_world_guess[i] = to_world(frame[i].p_body);
  placed_pose = pose;
}

// landmark_of = the association of the observations where place_frame() put them.
void IterativeSolver::Impl::associate_placed(MatchingMode mode, double gate) {
  associator.associate(p_world_guess.data(), frame_size, config.association, mode, config.assignment, gate,
                       landmark_of.data());
}

void IterativeSolver::Impl::associate(const Pose2& pose, MatchingMode mode, double gate) {
  place_frame(pose);
  associate_placed(mode, gate);
}

// An observation's weight in the fit: its confidence, divided by its variance relative to
// min_sigma^2 when it carries a covariance (the weighted least squares of the pose estimate with
// weights 1 / sigma_i^2; isotropic, from the mean of the two variances).
double IterativeSolver::Impl::point_weight(const Observation& o) const {
  const double variance = 0.5 * o.covariance.trace();
  // No covariance (or one without variance, which no projection gives): the paper's weight.
  if (!config.covariance_weighting || !(variance > 0.0)) return o.confidence;
  const double floor = std::max(config.min_point_sigma * config.min_point_sigma, 1e-12);
  const double reference = std::max(config.min_sigma * config.min_sigma, floor);
  return o.confidence * reference / std::max(variance, floor);
}

int IterativeSolver::Impl::gather_pairs(const int* matched) {
  int n = 0;
  const auto& landmarks = map.landmarks();
  for (int i = 0; i < frame_size; ++i) {
    if (matched[i] < 0) continue;
    pair_body[n] = frame[i].p_body;
    pair_world[n] = landmarks[matched[i]].p_world;
    pair_weight[n] = point_weight(frame[i]);
    pair_observation[n] = i;
    ++n;
  }
  return n;
}

// The gathered pairs' pose. Kabsch also gives its pose's transform, which becomes transform_of's
// cache: the association, score and checks that follow at that pose need no sincos.
PoseFit IterativeSolver::Impl::estimate(int pairs) {
  if (config.estimator != PoseEstimator::Kabsch)
    return estimate_pose(config.estimator, pair_body.data(), pair_world.data(), pair_weight.data(), pairs);
  const PoseFit fit =
      detail::fit_kabsch(pair_body.data(), pair_world.data(), pair_weight.data(), pairs, transform);
  if (fit.status == PoseFitStatus::Ok) transform_pose = fit.pose;
  return fit;
}

double IterativeSolver::Impl::score(const Pose2& pose, const int* matched) {
  const double unmatched =
      config.max_match_distance > 0.0 ? config.max_match_distance : config.unmatched_cost;
  // run() scores the pose its last step placed the frame at: the same transform, the same bits.
  place_frame(pose);
  double sum = 0.0, matched_sum = 0.0, worst = 0.0;
  int count = 0;
  for (int i = 0; i < frame_size; ++i) {
    if (matched[i] < 0) {
      sum += unmatched;
      continue;
    }
    // Eigen's norm() is the root of squaredNorm(): stored squared, the residual is the same bits.
    residual_sq_of[i] = (p_world_guess[i] - map.landmarks()[matched[i]].p_world).squaredNorm();
    const double residual = std::sqrt(residual_sq_of[i]);
    sum += residual;
    matched_sum += residual;
    worst = std::max(worst, residual);
    ++count;
  }
  residuals_count = count;
  residuals_sum = matched_sum;
  residuals_worst = worst;
  residuals_pose = pose;
  residuals_matching = matched;
  return frame_size > 0 ? sum / frame_size : std::numeric_limits<double>::infinity();
}

bool IterativeSolver::Impl::has_residuals_for(const Pose2& pose, const int* matched) const {
  return matched == residuals_matching && pose.x == residuals_pose.x && pose.y == residuals_pose.y &&
         pose.theta == residuals_pose.theta;
}

// Algorithm 1: match at the current guess, estimate, repeat until the pose (equivalently the
// matching) stops changing or max_iterations match-and-estimate steps were made.
Run IterativeSolver::Impl::run(MatchingMode mode, const Pose2& guess) {
  Run result;
  result.pose = guess;
  for (int iteration = 1; iteration <= config.max_iterations; ++iteration) {
    // The same matching as last time would give the same estimate: converged. Most often every
    // observation is plainly still nearest its landmark, which the associator can tell without
    // associating again (on the benchmark frames, in most of the typed runs' second steps).
    place_frame(result.pose);
    if (iteration > 1 && associator.keeps_matching(p_world_guess.data(), frame_size, config.association, mode,
                                                   config.assignment, config.max_match_distance,
                                                   previous_landmark_of.data())) {
      result.ended_nearest = true;
      break;
    }
    associate_placed(mode, config.max_match_distance);
    if (iteration > 1 &&
        std::equal(landmark_of.begin(), landmark_of.begin() + frame_size, previous_landmark_of.begin()))
      break;
    const int pairs = gather_pairs(landmark_of.data());
    const PoseFit fit = estimate(pairs);
    if (fit.status != PoseFitStatus::Ok) {
      result.status = status_of(fit.status);
      return result;
    }
    // Squared, without position_distance's hypot (a libm call per iteration; no overflow to guard
    // against within the 100 m bound prepare_frame puts on the observations).
    const double dx = fit.pose.x - result.pose.x, dy = fit.pose.y - result.pose.y;
    const bool converged = dx * dx + dy * dy < config.convergence_epsilon * config.convergence_epsilon &&
                           heading_distance(fit.pose, result.pose) < config.convergence_epsilon;
    result.pose = fit.pose;
    result.iterations = iteration;
    // The matching just estimated from becomes the previous one; the next association overwrites
    // the other buffer. (A swap of the two, not a copy: both are sized alike.)
    std::swap(landmark_of, previous_landmark_of);
    if (converged) break;
  }
  // previous_landmark_of holds the matching the final pose was estimated from.
  std::swap(landmark_of, previous_landmark_of);
  result.status = result.iterations > 0 ? SolveStatus::Ok : SolveStatus::TooFewLandmarks;
  result.score = score(result.pose, landmark_of.data());
  return result;
}

// Paper, "Outlier Dropping": RANSAC over 3-pair subsets keeps the largest consistent set; the pose
// is re-estimated from it, then every observation gets one more association from that pose, gated
// at the inlier threshold, so an observation that was mismatched (not a false detection) comes back.
bool IterativeSolver::Impl::drop_outliers(Pose2& pose, MatchingMode mode, std::vector<int>& matched) {
  const OutlierConfig& oc = config.outliers;
  if (!oc.enabled) return false;
  // The matched residuals' sum and largest, as score() found them at this pose (the common case:
  // run() scores its final pose) or measured here; the same sums in the same order either way.
  int pairs = 0;
  double error_sum = 0.0, worst = 0.0;
  if (has_residuals_for(pose, matched.data())) {
    pairs = residuals_count, error_sum = residuals_sum, worst = residuals_worst;
  } else {
    pairs = gather_pairs(matched.data());
    const detail::RigidTransform& to_world = transform_of(pose);
    for (int k = 0; k < pairs; ++k) {
      const double residual = (to_world(pair_body[k]) - pair_world[k]).norm();
      error_sum += residual;
      worst = std::max(worst, residual);
    }
  }
  if (pairs <= oc.min_landmarks_exclusive) return false;
  const bool mean_too_high = error_sum / pairs > oc.mean_error_threshold;
  const bool single_outlier = oc.max_residual > 0.0 && worst > oc.max_residual;
  if (!mean_too_high && !single_outlier) return false;

  gather_pairs(matched.data());
  const int inliers =
      ransac.find_inliers(pair_body.data(), pair_world.data(), pair_weight.data(), pairs, oc, inlier.data());
  if (inliers < 3 || inliers == pairs) return false;
  for (int k = 0; k < pairs; ++k)
    if (!inlier[k]) matched[pair_observation[k]] = -1;
  residuals_matching = nullptr;
  const int inlier_pairs = gather_pairs(matched.data());
  const PoseFit inlier_fit = estimate(inlier_pairs);
  if (inlier_fit.status != PoseFitStatus::Ok) return false;
  pose = inlier_fit.pose;

  const double gate = config.max_match_distance > 0.0
                          ? std::min(config.max_match_distance, oc.inlier_threshold)
                          : oc.inlier_threshold;
  associate(pose, mode, gate);
  const int rematched = gather_pairs(landmark_of.data());
  if (rematched >= inlier_pairs) {
    const PoseFit refit = estimate(rematched);
    if (refit.status == PoseFitStatus::Ok) {
      pose = refit.pose;
      std::copy(landmark_of.begin(), landmark_of.begin() + frame_size, matched.begin());
    }
  }
  return true;
}

// Identical matching is run when it could change the answer: when an observation is unmatched, an
// outlier was dropped, the typed answer would be rejected (mean error over max_mean_error), or the
// type-agnostic assignment at the typed pose differs from the typed matching. Otherwise the typed
// answer is a fixed point of Algorithm 1 with identical matching (one more iteration from it
// matches the same way and estimates the same pose) and good enough to keep, so the second run is
// skipped. This condition is weaker than "every observation holds its nearest landmark of any
// type", so the second run happens on fewer frames; on the benchmark frames it still happens on
// every frame where identical matching gives the lower error. A rejected typed answer still gets
// the second run: from the guess it may find a far better matching that is not a fixed point near
// the typed pose (docs/algorithm.md, "ILM", Departure).
bool IterativeSolver::Impl::typed_result_is_consistent(const Run& typed) {
  if (typed.status != SolveStatus::Ok || typed.outliers_dropped || typed.score > config.max_mean_error)
    return false;
  for (int i = 0; i < frame_size; ++i)
    if (separate_landmark_of[i] < 0) return false;
  place_frame(typed.pose);
  if (config.association == Association::OptimalAssignment && config.max_match_distance <= 0.0 &&
      config.assignment == AssignmentMethod::JonkerVolgenantCrouse)
    return associator.is_typeless_optimum(p_world_guess.data(), frame_size, separate_landmark_of.data(),
                                          typed.ended_nearest);
  // Nearest neighbours, gated or Hungarian: when every observation holds its nearest landmark of
  // any type (one to one, as the typed matching is), that is the type-agnostic association too;
  // else associate.
  bool all_nearest = true;
  for (int i = 0; i < frame_size; ++i)
    all_nearest = all_nearest && associator.is_nearest_landmark(p_world_guess[i], separate_landmark_of[i]);
  if (all_nearest) return true;
  associate_placed(MatchingMode::Identical, config.max_match_distance);
  return std::equal(landmark_of.begin(), landmark_of.begin() + frame_size, separate_landmark_of.begin());
}

// One matching mode's full answer: Algorithm 1, then outlier dropping on its own matching, so
// that separate and identical matching are compared after each has dropped its outliers (a
// false detection lowers identical matching's raw error by taking a near landmark of another type).
Run IterativeSolver::Impl::run_and_refine(MatchingMode mode, const Pose2& guess, std::vector<int>& matched) {
  Run r = run(mode, guess);
  std::swap(landmark_of, matched);
  if (r.status != SolveStatus::Ok) return r;
  r.outliers_dropped = drop_outliers(r.pose, mode, matched);
  if (r.outliers_dropped) r.score = score(r.pose, matched.data());
  return r;
}

void IterativeSolver::Impl::finish(const Pose2& pose, const std::vector<int>& matched, SolveResult& out) {
  const int pairs = gather_pairs(matched.data());
  const detail::RigidTransform& to_world = transform_of(pose);
  const bool scored = has_residuals_for(pose, matched.data());
  double sum = 0.0;
  for (int k = 0; k < pairs; ++k) {
    pair_residual_sq[k] =
        scored ? residual_sq_of[pair_observation[k]] : (to_world(pair_body[k]) - pair_world[k]).squaredNorm();
    const double residual = std::sqrt(pair_residual_sq[k]);
    sum += residual;
    out.matches.push_back({frame_source[pair_observation[k]], matched[pair_observation[k]], residual});
  }
  // Gathered in frame order, which is the caller's order unless a merged duplicate took an earlier
  // detection's place (prepare_frame).
  if (merged_any)
    std::sort(out.matches.begin(), out.matches.end(),
              [](const Match& a, const Match& b) { return a.observation < b.observation; });
  out.pose = pose;
  out.inliers = pairs;
  out.mean_error = pairs > 0 ? sum / pairs : 0.0;
  out.covariance = detail::fit_covariance(to_world, pair_body.data(), pair_world.data(), pair_weight.data(),
                                          pairs, config.min_sigma, pair_residual_sq.data());
  if (pairs < std::max(config.min_landmarks, 2))
    out.status = SolveStatus::TooFewLandmarks;
  else if (out.mean_error > config.max_mean_error)
    out.status = SolveStatus::HighError;
  else
    out.status = SolveStatus::Ok;
}

IterativeSolver::IterativeSolver(const FieldMap& map, const IlmConfig& config)
    : impl_(std::make_unique<Impl>(map, config)) {}
IterativeSolver::~IterativeSolver() = default;
IterativeSolver::IterativeSolver(IterativeSolver&&) noexcept = default;
IterativeSolver& IterativeSolver::operator=(IterativeSolver&&) noexcept = default;

const IlmConfig& IterativeSolver::config() const {
  return impl_->config;
}
const FieldMap& IterativeSolver::map() const {
  return impl_->map;
}

void IterativeSolver::solve(const Observation* observations, int count, const Pose2& guess,
                            SolveResult& out) {
  Impl& s = *impl_;
  out.matches.clear();
  out.pose = guess;
  out.covariance = Eigen::Matrix3d::Identity() * 1e6;
  out.iterations = 0;
  out.inliers = 0;
  out.mean_error = 0.0;
  out.outliers_dropped = false;
  out.matching_used =
      s.config.matching == MatchingMode::Identical ? MatchingMode::Identical : MatchingMode::Separate;
  if (!guess.is_finite()) {
    out.status = SolveStatus::InvalidInput;
    out.duplicates_merged = 0;
    return;
  }
  out.status = s.prepare_frame(observations, count, out.duplicates_merged);
  if (out.status != SolveStatus::Ok) return;

  // Paper, "Data Association": match per type and ignoring types, keep the lower error.
  Run kept;
  const std::vector<int>* kept_matching = &s.separate_landmark_of;
  if (s.config.matching != MatchingMode::Identical)
    kept = s.run_and_refine(MatchingMode::Separate, guess, s.separate_landmark_of);
  if (s.config.matching == MatchingMode::Identical ||
      (s.config.matching == MatchingMode::Both && !s.typed_result_is_consistent(kept))) {
    const Run identical = s.run_and_refine(MatchingMode::Identical, guess, s.identical_landmark_of);
    const bool better = identical.status == SolveStatus::Ok &&
                        (kept.status != SolveStatus::Ok || identical.score < kept.score - 1e-12);
    if (better || s.config.matching == MatchingMode::Identical) {
      kept = identical;
      kept_matching = &s.identical_landmark_of;
      out.matching_used = MatchingMode::Identical;
    }
  }
  out.iterations = kept.iterations;
  out.outliers_dropped = kept.outliers_dropped;
  if (kept.status != SolveStatus::Ok) {
    out.status = kept.status;
    return;
  }
  s.finish(kept.pose, *kept_matching, out);
}

SolveResult IterativeSolver::solve(const std::vector<Observation>& observations, const Pose2& guess) {
  SolveResult result;
  result.matches.reserve(observations.size());
  solve(observations.data(), static_cast<int>(observations.size()), guess, result);
  return result;
}

}  // namespace ilm
