# Iterative Landmark Matching solver settings (ilm::IlmConfig, common/core/include/ilm/core/estimation/ilm_config.hpp).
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
# off by about 0.2 rad, a poor pose alone; but its covariance (min_sigma, fit geometry) says so, and
# fused with odometry it still corrects the drift while the robot sees little (facing a touch line).
# Measured on ilm-make-sample-log logs (5 shapes x seeds 5 and 6, paper and hard detections, one
# lap, ilm-localize with the EKF): 2 instead of 3 lowered the fused position RMSE in 13 of the 20
# (zigzag 0.202 -> 0.126 m), left it within 0.001 m in 3 and raised it by 0.001-0.010 m in 4.
# Use 3 without odometry fusion.
# Integer in [1, 4096] and at most max_observations.
min_landmarks: 2

# Frames with more observations give TooManyLandmarks; the solver's scratch memory is sized from
# this at construction, so nothing is allocated per frame. Integer in [1, 4096].
max_observations: 64

# Same-type detections closer than this [m] are merged into one detection before matching. >= 0.
duplicate_radius: 0.05

# A frame with a landmark farther than this [m] from the robot is malformed and dropped
# (InvalidInput, counted in the solver's health): no camera sees a landmark that far. > 0.
max_observation_distance: 100.0

# A final mean matching error above this [m] gives the status HighError: with the paper's +-0.5 m
# detection noise a correct fit averages 0.2-0.35 m, a wrong matching that survives is usually above
# 0.6 m. > 0.
max_mean_error: 0.6

# Floor [m] of the residual standard deviation used to scale the pose covariance, so a fit of few
# landmarks (whose residuals understate the noise) does not claim near-zero uncertainty. Set it near
# the detector's per-coordinate noise (uniform +-0.5 m has sigma 0.29 m): 0.3 fused better than 0.2
# (which let a few-landmark fit claim too much) in 19 of the 20 logs above (one +0.006 m). > 0.
min_sigma: 0.3

# Observations that carry a covariance (a camera projection's points, docs/camera.md) are weighted
# in the pose fit by confidence x min_sigma^2 / (their mean variance), so a far point, uncertain in
# range, counts less than a near one (tools/compare_point_weights.sh: 0.153 m fused against 0.248 m
# with unit weights over 30 camera logs). Observations without one keep their confidence as the
# weight. true or false.
covariance_weighting: true
# Floor [m] of an observation's sigma in that weight, so that no single point dominates. > 0.
min_point_sigma: 0.03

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

# Global localization ("Global Localization"): ILM from several hypotheses, keeping the best.
global:
  # Accept only a frame with more than this many matched landmarks; the paper uses 5. Integer >= 2.
  min_landmarks_exclusive: 5
  # Accept only a mean matching error [m] below this; the paper uses 0.5. > 0.
  max_mean_error: 0.5
  # Start hypotheses on both own touch lines at x = -fraction * field_length / 2, facing the
  # field. The paper's six are [0.25, 0.5, 0.75] with heading offset [0]; with those alone a robot
  # standing between two of them sometimes converged to a wrong matching that passed the test, so
  # the default is denser. Numbers in [0, 1].
  start_x_fractions: [0.1, 0.25, 0.4, 0.55, 0.7, 0.85]
  # Heading offsets [rad] tried at every start position. Numbers in [-pi, pi].
  start_heading_offsets: [0.0, -0.4, 0.4]
  # A start solution must lie in the own half, x <= this [m]: the rules break the symmetry there.
  start_max_x: 0.5
  # Whole-field grid for a lost or carried robot: spacing [m] (>= 0.1), headings per position
  # (integer in [1, 360]) and ILM iterations per hypothesis (integer >= 1).
  grid_spacing: 1.5
  grid_headings: 8
  grid_max_iterations: 8
  # Candidates whose error is within this [m] of the best are reported too (the field's mirror
  # image always is). >= 0.
  ambiguity_margin: 0.05
  # Candidates closer than this [m] and this heading [rad] are one candidate. >= 0.
  distinct_distance: 1.0
  distinct_heading: 0.5

# Frame-to-frame tracking: when to reject a frame and when the robot counts as lost.
tracker:
  # false: plain mode, the paper's framework and nothing else: global localization from the start
  # hypotheses, then every frame's ILM fix is taken and is the next frame's guess (no gates, no lost
  # state, none of the keys below but detection_noise's). `ilm-localize --tracker off` does the same.
  # Kept to compare the tracker with the method it wraps (tests/unit/test_tracker_sweep.cpp).
  enabled: true
  # The detector's noise [m]: half the width of a uniform error on each body-frame coordinate (the
  # paper's simulation: 0.5). A fix whose mean residual is above residual_noise_factor times the
  # RMS length of that noise (0.5 * sqrt(2/3) = 0.41 m) plus residual_floor [m] is a wrong matching,
  # not noise. With 0.5 the bound (0.87 m) is above the solver's max_mean_error and never acts; set
  # it to your detector's noise (0 for exact simulated points). detection_noise >= 0,
  # residual_noise_factor > 0, residual_floor >= 0.
  detection_noise: 0.5
  residual_noise_factor: 2.0
  residual_floor: 0.05
  # Consecutive contradicting frames (frames with too few landmarks do not count) before the robot
  # is lost and the whole field is searched. Integer >= 1.
  lost_after_rejections: 8
  # A fix farther from the guess than max_speed [m/s] * time since the last fix + jump_margin [m]
  # (at most max_jump [m]) is a wrong estimate; likewise for the heading with max_turn_rate [rad/s]
  # and heading_margin [rad]. max_speed, max_turn_rate, max_jump > 0; margins >= 0.
  max_speed: 2.0
  max_turn_rate: 6.0
  jump_margin: 0.6
  max_jump: 3.0
  heading_margin: 0.5
  # With a fused prior, a fix beyond those margins is still taken when its squared Mahalanobis
  # distance from the prior, under the fix's own covariance, is at most prior_gate (3 dof; 16.27 is
  # the 0.999 quantile, as the EKF's gate): far landmarks on one side fix the pose poorly along one
  # direction and the covariance says so. Measured on 30 logs (5 shapes x seeds 3, 5, 6 x paper and
  # hard detections, ilm-localize, ILM + EKF, with the tracker's heading-aware mirror test of the
  # same change): better in 27, within 0.001 m in 3, mean -0.008 m; ILM alone (no prior) unchanged.
  # 0 = margins only. >= 0.
  prior_gate: 16.27
  # A fused state is a prior (ilm-solver's guess, ilm-amcl's restart) only while it is sharp and
  # current: at most prior_max_age [s] older than the frame, with an RMS position sigma of at most
  # prior_max_position_sigma [m] and a heading sigma of at most prior_max_heading_sigma [rad]. A
  # vague or stale state taken as certain would make the solver confirm it. All > 0.
  prior_max_age: 0.3
  prior_max_position_sigma: 0.5
  prior_max_heading_sigma: 0.5
  # When lost, search the whole field (true) or only the start hypotheses (false).
  relocalize_anywhere: true
  # A whole-field relocalization is taken only once this many consecutive frames (the first
  # included) agree with it; 1 takes it at once. Integer >= 1.
  relocalization_confirmations: 3
  # Without odometry (no fused prior ever given), a whole-field relocalization takes a solution of
  # more than this many matches instead of the global search's min_landmarks_exclusive (5): a
  # narrow or short-range camera rarely sees six (docs/tracker-sweep.md). -1: the global one.
  # Integer in [-1, 4096].
  relocalization_min_landmarks_without_odometry: 3
  # When a frame does not fit from the guess, retry from the same position with this many headings
  # (a robot that turned while it saw too little). 0 or 1 disables it. Integer in [0, 360].
  heading_hypotheses: 8
  # Without a fused prior, after this long [s] without a fix the robot may face anywhere: the fix
  # from the held heading competes with those from the heading_hypotheses other headings, the
  # lowest error wins (docs/robustness.md, ilm-sim stopped 3 s). 0 = never. >= 0.
  search_headings_after_gap: 1.5
  # A retried heading is accepted only with at least this many matches (integer >= 3) and a mean
  # error [m] below confident_max_mean_error (> 0).
  confident_min_inliers: 5
  confident_max_mean_error: 0.35
  # [m] Two robots' centres are never closer than this: with a team (ilm-solver --team), a fix or a
  # relocalization candidate within it of a teammate's sharp shared position, while the spot's
  # mirror is free, is not taken (the robot cannot stand there; its mirror can). Below a humanoid's
  # body width, so that a robot truly beside a teammate is not pushed away. 0 = off. >= 0.
  teammate_clearance: 0.3
  # With a fused prior, a frame of exactly one landmark gives a position fix: the prior's heading
  # turns the landmark's body-frame position into the robot's position (ILM needs two landmarks).
  # Only while tracking. common/core/include/ilm/core/tracking/single_landmark_fix.hpp. Measured on the 30
  # logs above (ilm-localize, ILM + EKF): better in 20 (zigzag, hard, seed 3: 0.143 -> 0.121 m),
  # within 0.001 m in 10.
  single_landmark:
    # [m] the nearest landmark of the observation's type within this of where the prior puts it;
    # 0 disables single-landmark fixes. >= 0.
    gate: 1.0
    # [m] and the next one of that type at least this much farther (else the match is a guess). >= 0.
    separation: 0.5
    # [rad] standard deviation of the fix's heading (the prior's, not measured): the fix's
    # covariance moves the position along the lever arm by it, so the filter corrects position. > 0.
    heading_sigma: 0.5

# Odometry fusion ("Filtering"): EKF on the paper's motion model, state (x, y, theta).
ekf:
  # Process noise added per second of prediction: position [m^2/s] per axis and heading [rad^2/s].
  # The defaults match the paper's simulated odometry (+-0.02 m, +-0.02 rad every 10 ms). > 0.
  position_noise_density: 0.015
  heading_noise_density: 0.015
  # Chi-square gate on the Mahalanobis distance of a correction (3 dof; 16.27 is the 0.999
  # quantile); 0 disables gating. >= 0.
  mahalanobis_gate: 16.27
  # After this many gated corrections in a row the filter resets to the next estimate (the
  # pose was lost; refusing every measurement would never recover). Integer >= 0 (0 = never reset).
  reset_after_rejections: 10
  # Longer prediction gaps [s] are split into steps of this length. > 0.
  max_prediction_step: 0.5

# Which filter fuses odometry with the solvers' pose estimates ("Filtering": EKF or particle
# filter; the paper's team used a particle filter at RoboCup 2024). Both place an estimate that
# arrives late at its frame's stamp and replay the later odometry (ilm::PoseFusion,
# common/core/include/ilm/core/fusion/pose_fusion_factory.hpp).
fusion:
  # ekf:      EkfFusion, the EKF of the ekf: section above
  # particle: ParticleFusion, the particle filter of particle: below
  filter: ekf
  # While no odometry comes (a stalled walking engine or state estimator, lost samples), for both
  # filters: an odometry sample's velocity holds for odometry_timeout [s] after its stamp; for the
  # time beyond it up to the next sample or estimate (measured in their stamps) the pose does not
  # move and its covariance grows by (max_speed * t)^2 per axis and (max_turn_rate * t)^2 in heading
  # (at most pi^2), so that the solver's next fix passes the gate instead of being refused as
  # implausible. The bounds are the robot's fastest walk and turn, as the tracker's jump test
  # assumes (tracker.max_speed, tracker.max_turn_rate). ilm-fusion's health says degraded while no
  # odometry has arrived for odometry_timeout (wall clock), and until an estimate is fused after it.
  # odometry_timeout > 0; max_speed [m/s], max_turn_rate [rad/s] >= 0 (0: no growth).
  odometry_timeout: 0.25
  max_speed: 2.0
  max_turn_rate: 6.0
  # The particle filter (ilm::ParticleFusionConfig, common/core/include/ilm/core/fusion/particle_fusion.hpp).
  # Not used with filter: ekf. Its history keeps the particle set after every event of the late-
  # estimate window: (window events + 1) * particles * 32 bytes, about 3.3 MB for 2 s and 200.
  particle:
    # Number of particles N. Integer in [2, 100000].
    particles: 200
    # Seed of the filter's random generator; fixed so a run always repeats. Integer in [0, 4294967295].
    seed: 1
    # Motion noise of every particle, as the EKF's process noise: variance added per second of
    # prediction, position [m^2/s] per axis and heading [rad^2/s]. The defaults match the paper's
    # simulated odometry (+-0.02 m, +-0.02 rad every 10 ms). > 0 (without it resampling collapses
    # the cloud onto a few poses).
    position_noise_density: 0.015
    heading_noise_density: 0.015
    # Longer prediction gaps [s] are split into steps of this length. > 0.
    max_prediction_step: 0.5
    # Systematic resampling when the effective sample size 1 / sum(w^2) falls below this fraction
    # of the particles. In (0, 1].
    resample_threshold: 0.5
    # Chi-square gate on the Mahalanobis distance of an estimate to the cloud's weighted mean, with
    # the cloud's covariance plus the estimate's (3 dof; 16.27 is the 0.999 quantile); 0 disables
    # gating. >= 0.
    mahalanobis_gate: 16.27
    # After this many gated estimates in a row the next one re-draws the cloud around itself (the
    # pose was lost). Integer >= 0 (0 = never reset).
    reset_after_rejections: 10

# Augmented Monte Carlo localization, the paper's baseline ("Field Test": aMCL with 200 particles),
# as Probabilistic Robotics (Thrun, Burgard, Fox) Table 8.3 has it; used by `ilm-localize --solver
# amcl` (ilm::AmclConfig, common/core/include/ilm/core/amcl/amcl.hpp). Not used by the ILM solver.
amcl:
  # Number of particles M; the paper's aMCL used 200. Integer in [1, 100000].
  particles: 200
  # Seed of the filter's random generator; fixed so a run always repeats. Integer in [0, 4294967295].
  seed: 1
  # Noise of the motion update (odometry v_forward, v_side, yaw rate over dt, the paper's model of
  # "Filtering"). Variances grow linearly with the distance walked, the angle turned and the time,
  # so the spread does not depend on the odometry rate. All >= 0; all 0 = the exact model.
  motion:
    # Variance per metre walked of each body-frame translation increment [m^2/m].
    translation_per_metre: 0.01
    # Heading variance per radian turned [rad^2/rad] and per metre walked [rad^2/m].
    rotation_per_radian: 0.01
    rotation_per_metre: 0.005
    # Random walk per second, walking or standing: translation [m^2/s] per axis, heading [rad^2/s].
    # The paper's simulated odometry (uniform +-0.02 m and +-0.02 rad per 10 ms) has 0.013.
    translation_per_second: 0.015
    rotation_per_second: 0.015
  # Standard deviation [m] of the Gaussian on the x/y distance between an observed landmark (moved
  # into the world by the particle) and the nearest map landmark of the same type. Uniform +-0.5 m
  # detection noise has 0.29 m; a little more keeps the filter from overconfidence. > 0.
  measurement_sigma: 0.35
  # Added to each observation's likelihood exp(-d^2 / 2 sigma^2), which is at most 1, so that a false
  # or misclassified detection scales a particle's weight by about this instead of zeroing it
  # (Table 6.4's random-measurement term). In (0, 1].
  likelihood_floor: 0.05
  # Resample (low-variance, Table 4.4) when the effective sample size 1 / sum(w^2) falls below this
  # fraction of M, or when random particles are due. In (0, 1].
  resample_threshold: 0.5
  # Averaging rates of the per-landmark likelihood, long-term (alpha_slow) and short-term
  # (alpha_fast), 0 < alpha_slow < alpha_fast <= 1 (Table 8.3). When the fit drops (a kidnapped
  # robot) each resampled particle is a random pose with probability max(0, 1 - w_fast / w_slow).
  alpha_slow: 0.001
  alpha_fast: 0.1
  # Random particles cover the field plus this border [m] around the touch and goal lines. >= 0.
  field_margin: 0.5
  # Spread of an initial distribution [m] per axis and [rad]: around the own half's touch lines
  # (the rules' start, facing the field; the default) or around --initial. >= 0.
  initial_position_sigma: 0.3
  initial_heading_sigma: 0.2
  # The estimate is the weighted mean of the heaviest cluster: connected cells of a grid of this
  # cell size [m] (> 0.01) and this many heading cells over 360 degrees (integer in [1, 360]).
  cluster_cell_size: 0.5
  cluster_heading_bins: 12
  # A cluster with at least this weight is a hypothesis; two of them give the status ambiguous
  # (for example a cloud split over the field's two mirrored halves). In (0, 0.5].
  significant_cluster_weight: 0.2
  # Below this weight of the best cluster the status is uncertain (no dominant hypothesis). In (0, 1].
  converged_cluster_weight: 0.5
