// Global localization (paper, "Global Localization"): the rules' six start hypotheses, and the
// whole-field grid with the field's point symmetry reported honestly.
#include <gtest/gtest.h>

#include <random>

#include "ilm/core/tracking/global_localizer.hpp"
#include "ilm/sim/camera.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

std::vector<Observation> noiseless_frame(const Pose2& pose, const sim::CameraModel& camera = {}) {
  std::mt19937 rng(1);
  sim::DetectionNoise n;
  n.position_noise = 0.0;
  return sim::observations_of(sim::observe(adult_map(), pose, camera, n, rng));
}

TEST(GlobalLocalizer, PapersSixStartHypothesesOnTheOwnTouchLinesFacingTheField) {
  GlobalLocalizerConfig paper;
  paper.start_x_fractions = {0.25, 0.5, 0.75};
  paper.start_heading_offsets = {0.0};
  GlobalLocalizer g(adult_map(), IlmConfig{}, paper);
  ASSERT_EQ(g.start_hypotheses().size(), 6u);
  for (const Pose2& p : g.start_hypotheses()) {
    EXPECT_LT(p.x, 0.0);
    EXPECT_DOUBLE_EQ(std::abs(p.y), 4.5);
    // Facing into the field: heading points away from the touch line.
    EXPECT_LT(std::sin(p.theta) * p.y, 0.0);
  }
}

TEST(GlobalLocalizer, FindsARobotStandingOnItsTouchLine) {
  GlobalLocalizer g(adult_map(), IlmConfig{}, GlobalLocalizerConfig{});
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(-6.0, -1.0), turn(-0.4, 0.4);
  int localized = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double side = trial % 2 ? 1.0 : -1.0;
    const Pose2 truth{ux(rng), side * 4.5, -side * M_PI / 2.0 + turn(rng)};
    const auto frame = noiseless_frame(truth);
    if (frame.size() <= 5) continue;  // the paper's rule: more than five landmarks
    const GlobalLocalizerResult r = g.localize_at_start(frame);
    ASSERT_EQ(r.status, SolveStatus::Ok) << "trial " << trial;
    EXPECT_POSE_NEAR(r.best.pose, truth, 1e-6, 1e-6);
    ++localized;
  }
  EXPECT_GT(localized, 20);
}

TEST(GlobalLocalizer, WaitsForAFrameWithMoreThanFiveLandmarks) {
  GlobalLocalizer g(adult_map(), IlmConfig{}, GlobalLocalizerConfig{});
  auto frame = noiseless_frame({-3.5, -4.5, M_PI / 2.0});
  ASSERT_GT(frame.size(), 5u);
  frame.resize(5);
  EXPECT_EQ(g.localize_at_start(frame).status, SolveStatus::NotLocalized);
}

TEST(GlobalLocalizer, AnywhereReportsTheTrueAndTheMirroredPose) {
  GlobalLocalizer g(adult_map(), IlmConfig{}, GlobalLocalizerConfig{});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-6.0, 6.0), uy(-4.0, 4.0), ut(-M_PI, M_PI);
  int tried = 0;
  for (int trial = 0; tried < 10 && trial < 200; ++trial) {
    const Pose2 truth{ux(rng), uy(rng), ut(rng)};
    const auto frame = noiseless_frame(truth);
    if (frame.size() <= 6) continue;
    ++tried;
    const GlobalLocalizerResult r = g.localize_anywhere(frame);
    ASSERT_EQ(r.status, SolveStatus::Ambiguous) << "trial " << trial;
    const auto has = [&](const Pose2& p) {
      return std::any_of(r.candidates.begin(), r.candidates.end(), [&](const Candidate& c) {
        return position_distance(c.pose, p) < 1e-6 && heading_distance(c.pose, p) < 1e-6;
      });
    };
    EXPECT_TRUE(has(truth)) << "trial " << trial;
    EXPECT_TRUE(has(mirrored_through_centre(truth))) << "trial " << trial;
  }
  EXPECT_EQ(tried, 10);
}

// The result's `best` is the solution of the first candidate, whichever of a tied pose and mirror
// that is: a caller that picks a candidate and compares it with the first relies on it (the tracker
// took a mirror's matches for the pose it had chosen before this held).
TEST(GlobalLocalizer, BestIsTheFirstCandidatesSolution) {
  GlobalLocalizer g(adult_map(), IlmConfig{}, GlobalLocalizerConfig{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> along(-6.0, 6.0), across(-4.0, 4.0), heading(-M_PI, M_PI);
  sim::DetectionNoise noise;
  noise.position_noise = 0.3;
  int checked = 0;
  for (int k = 0; k < 150; ++k) {
    const Pose2 pose{along(rng), across(rng), heading(rng)};
    const GlobalLocalizerResult r =
        g.localize_anywhere(sim::observations_of(sim::observe(adult_map(), pose, {}, noise, rng)));
    if (r.candidates.empty()) continue;
    ++checked;
    EXPECT_NEAR(position_distance(r.best.pose, r.candidates.front().pose), 0.0, 1e-9) << "frame " << k;
    EXPECT_NEAR(heading_distance(r.best.pose, r.candidates.front().pose), 0.0, 1e-9) << "frame " << k;
  }
  EXPECT_GT(checked, 30);
}

TEST(GlobalLocalizer, FrameErrorsPassThrough) {
  GlobalLocalizer g(adult_map(), IlmConfig{}, GlobalLocalizerConfig{});
  auto frame = noiseless_frame({-3.5, -4.5, M_PI / 2.0});
  frame[0].p_body.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(g.localize_anywhere(frame).status, SolveStatus::InvalidInput);
}

}  // namespace
}  // namespace ilm
