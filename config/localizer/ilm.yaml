# Iterative Landmark Matching solver settings (ilm::IlmConfig, common/core/include/ilm/core/ilm_config.hpp).
#
# Read by ilm::load_solver_config (common/config/src/solver_config.cpp). Every key is optional and
# defaults to the value shown here, which is the paper's choice; unknown keys, values of the wrong
# type and values out of range are errors naming the key. Quoted section names and Algorithm 1
# refer to the Iterative Landmark Matching paper. Lengths are in metres.

# How each iteration pairs observations with map landmarks ("Iterative Closest Point" vs
# "Data Association"):
#   optimal:           one-to-one optimal linear assignment (ILM)
#   nearest_neighbour: each observation takes its nearest landmark, possibly shared (ICP baseline)
association: optimal

# Which assignment problems are solved ("Data Association"):
#   separate:  one per landmark type, so an L only matches an L
#   identical: one over all landmarks, types ignored (robust to misclassification)
#   both:      run both and keep the result with the lower error (the paper's choice)
matching: both

# Linear assignment solver ("Data Association"):
#   jv:        shortest augmenting path Jonker-Volgenant, Crouse's rectangular variant (fastest)
#   hungarian: Kuhn-Munkres
assignment: jv

# Closed-form rigid 2D fit from the matched pairs ("Pose Estimation"):
#   kabsch: weighted Kabsch / Umeyama without scale (exact least squares)
#   dlt:    direct linear transform, then theta = atan2(b, a)
estimator: kabsch

# Maximum match-and-estimate rounds of Algorithm 1 (Iterative Landmark Matching); 1 is a single
# round (the paper's "iteration 1"), the paper times ILM with 4. Integer >= 1.
max_iterations: 4

# Algorithm 1 stops early when the pose changes by less than this between rounds [m and rad].
# >= 0; 0 stops only on an exactly repeated pose.
convergence_epsilon: 1.0e-9

# Gating distance [m]: an observation whose best available match is farther stays unmatched.
# 0 disables gating, so every observation is matched as in the paper. >= 0.
max_match_distance: 0.0

# Cost [m] charged per unmatched observation when the separate and identical matchings are compared
# ("Data Association"), so matching fewer observations does not look like a better fit. With gating
# on, the gate is used instead. >= 0.
unmatched_cost: 1.0

# Fewer matched observations than this give the status TooFewLandmarks. Two points fix a pose
# exactly but leave no redundancy: with the paper's +-0.5 m detection noise a 2-landmark heading is
# off by about 0.2 rad, so 3 is the default. Integer in [1, 4096] and at most max_observations.
min_landmarks: 3

# Frames with more observations give TooManyLandmarks; the solver's scratch memory is sized from
# this at construction, so nothing is allocated per frame. Integer in [1, 4096].
max_observations: 64

# Same-type detections closer than this [m] are merged into one detection before matching. >= 0.
duplicate_radius: 0.05

# A final mean matching error above this [m] gives the status HighError: with the paper's +-0.5 m
# detection noise a correct fit averages 0.2-0.35 m, a wrong matching that survives is usually above
# 0.6 m. > 0.
max_mean_error: 0.6

# Floor [m] of the residual standard deviation used to scale the pose covariance, so a fit of few
# landmarks (whose residuals understate the noise) does not claim near-zero uncertainty. Set it near
# the detector's per-coordinate noise (uniform +-0.5 m has sigma 0.29 m). > 0.
min_sigma: 0.2

# Outlier dropping ("Outlier Dropping"): when the mean matching error exceeds mean_error_threshold
# (or one match's residual exceeds max_residual) and more than min_landmarks_exclusive landmarks are
# matched, RANSAC over 3-pair subsets finds the inliers and the pose is re-estimated from them.
outliers:
  # Run outlier dropping at all (true or false).
  enabled: true
  # Mean matching error [m] above which outlier dropping runs; the paper uses 0.5. >= 0.
  mean_error_threshold: 0.5
  # Residual [m] of a single match above which outlier dropping runs too: two false detections
  # among eight true ones keep the mean under 0.5 m yet bias the pose. 0 = the paper's test only. >= 0.
  max_residual: 1.0
  # RANSAC runs only with more than this many matches; the paper uses "more than 5". Integer in
  # [2, 4096] (a 3-pair subset needs at least 3 matches).
  min_landmarks_exclusive: 5
  # Residual [m] under which a pair supports a RANSAC pose hypothesis. > 0.
  inlier_threshold: 0.75
  # Random 3-pair subsets tried (every subset when there are fewer). Integer >= 1.
  ransac_iterations: 60
  # Seed of RANSAC's random generator; fixed so a frame always gives the same answer.
  # Integer in [0, 4294967295].
  seed: 1
