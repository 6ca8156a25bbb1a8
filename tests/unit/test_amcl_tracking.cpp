// aMCL on simulated runs (common/sim): convergence from the rules' start distribution on the paper's
// field-test trajectories to the paper's aMCL accuracy (paper, "Field Test": 0.24-0.29 m position
// RMSE), recovery of a kidnapped robot through random-particle injection (Probabilistic Robotics
// Table 8.3), and repeatability with a seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ilm/core/amcl/amcl.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

constexpr double kFrameDt = 0.05;     // [s] 20 Hz frames, as ilm-make-sample-log writes them
constexpr double kOdometryDt = 0.01;  // [s] 100 Hz odometry with the paper's drift

/// Drives an Amcl through a simulated run: odometry at 100 Hz, a frame every 50 ms.
class SimulatedRun {
 public:
  SimulatedRun(sim::TrajectoryShape shape, unsigned seed)
      : trajectory_(sim::Trajectory::make(shape, FieldDimensions::adult_size(), {})), rng_(seed) {}

  /// Advances to the next frame; returns the truth at the frame. `offset` is added to the truth
  /// (a kidnapped robot: the world moved under the filter).
  Pose2 step(Amcl& amcl, const Pose2* teleport = nullptr) {
    for (int k = 0; k < 5; ++k, t_ += kOdometryDt) {
      const sim::TrajectorySample s = trajectory_.at(t_);
      amcl.add_odometry(t_, sim::noisy_odometry(s.velocity, kOdometryDt, {}, rng_));
    }
    Pose2 truth = trajectory_.at(t_).pose;
    if (teleport) truth = teleport->compose(truth);
    const auto observations = sim::observations_of(sim::observe(test::adult_map(), truth, {}, {}, rng_));
    last_ = amcl.add_frame(t_, observations);
    return truth;
  }
  double time() const { return t_; }
  double lap_end() const { return trajectory_.entry_duration() + trajectory_.lap_duration(); }
  const AmclEstimate& last() const { return last_; }

 private:
  sim::Trajectory trajectory_;
  std::mt19937 rng_;
  double t_ = 0.0;
  AmclEstimate last_;
};

struct TrackingCase {
  const char* name;
  sim::TrajectoryShape shape;
  unsigned seed;
};

class AmclTracking : public ::testing::TestWithParam<TrackingCase> {};

TEST_P(AmclTracking, ConvergesFromTheSidelineToThePapersAccuracy) {
  Amcl amcl(test::adult_map());
  SimulatedRun run(GetParam().shape, GetParam().seed);
  AccuracyStats after_convergence;
  int ok_frames = 0, frames = 0;
  while (run.time() < run.lap_end()) {
    const Pose2 truth = run.step(amcl);
    if (run.time() < 3.0) continue;  // the robot stands 2 s on the touch line; allow 1 s more
    ++frames;
    ok_frames += run.last().status == AmclStatus::Ok ? 1 : 0;
    after_convergence.add(run.last().pose, truth);
  }
  const double rmse = after_convergence.position_rmse();
  RecordProperty("position_rmse_m", std::to_string(rmse));
  std::printf("%s: aMCL position RMSE %.3f m (max %.3f m), heading RMSE %.2f deg over %ld frames\n",
              GetParam().name, rmse, after_convergence.max_position(),
              after_convergence.heading_rmse() * 180.0 / M_PI, after_convergence.count());
  EXPECT_LT(rmse, 0.35) << "paper: aMCL 0.24-0.29 m";
  EXPECT_LT(after_convergence.heading_rmse(), 6.0 * M_PI / 180.0);
  EXPECT_GT(ok_frames, frames * 9 / 10) << "the cloud should have one dominant cluster";
}

INSTANTIATE_TEST_SUITE_P(FieldTestShapes, AmclTracking,
                         ::testing::Values(TrackingCase{"C", sim::TrajectoryShape::C, 3},
                                           TrackingCase{"X", sim::TrajectoryShape::X, 3},
                                           TrackingCase{"Zigzag", sim::TrajectoryShape::Zigzag, 3},
                                           TrackingCase{"Rectangle", sim::TrajectoryShape::Rectangle, 4}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(AmclKidnapping, RecoversWithinAFewSecondsThanksToInjection) {
  Amcl amcl(test::adult_map());
  SimulatedRun run(sim::TrajectoryShape::Rectangle, 11);
  while (run.time() < 10.0) run.step(amcl);
  ASSERT_EQ(run.last().status, AmclStatus::Ok);
  // Carry the robot 4 m sideways and turn it by 90 degrees: every particle now explains nothing.
  const Pose2 teleport{2.0, -4.0, M_PI / 2.0};
  int injected = 0, recovered_at = -1;
  Pose2 truth_at_end;
  constexpr int kMaxFrames = 400;  // 20 s
  for (int frame = 0; frame < kMaxFrames && recovered_at < 0; ++frame) {
    const Pose2 truth = run.step(amcl, &teleport);
    truth_at_end = truth;
    injected += run.last().injected;
    // The field is point-symmetric: without a history, the mirrored pose explains the frames as well.
    const Pose2& e = run.last().pose;
    const bool near =
        std::min(position_distance(e, truth), position_distance(e, mirrored_through_centre(truth))) < 0.5;
    if (run.last().status == AmclStatus::Ok && near) recovered_at = frame;
  }
  std::printf(
      "kidnapped: recovered after %d frames (%s pose), %d random particles injected\n", recovered_at,
      recovered_at >= 0 && position_distance(run.last().pose, truth_at_end) < 0.5 ? "true" : "mirrored",
      injected);
  EXPECT_GT(injected, 0) << "w_fast fell below w_slow: Table 8.3 injects random particles";
  ASSERT_GE(recovered_at, 0) << "not recovered within " << kMaxFrames << " frames";
}

TEST(AmclKidnapping, WithoutInjectionTheFilterStaysLost) {
  // The oracle of the previous test: with alpha_fast barely above alpha_slow injection never
  // happens, and the cloud stays where the robot was.
  AmclConfig config;
  config.alpha_slow = 0.001;
  config.alpha_fast = 0.0011;
  Amcl amcl(test::adult_map(), config);
  SimulatedRun run(sim::TrajectoryShape::Rectangle, 11);
  while (run.time() < 10.0) run.step(amcl);
  const Pose2 teleport{2.0, -4.0, M_PI / 2.0};
  int recovered = 0;
  for (int frame = 0; frame < 100; ++frame) {
    const Pose2 truth = run.step(amcl, &teleport);
    recovered += position_distance(run.last().pose, truth) < 0.5 ? 1 : 0;
  }
  EXPECT_LT(recovered, 10);
}

TEST(AmclDeterminism, TheSameSeedRepeatsTheRunAndAnotherSeedDiffers) {
  const auto run_once = [](std::uint32_t seed) {
    AmclConfig config;
    config.seed = seed;
    Amcl amcl(test::adult_map(), config);
    SimulatedRun run(sim::TrajectoryShape::X, 5);
    while (run.time() < 8.0) run.step(amcl);
    return amcl.particles();
  };
  const auto a = run_once(7), b = run_once(7), c = run_once(8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].pose.x, b[i].pose.x) << i;
    ASSERT_EQ(a[i].pose.theta, b[i].pose.theta) << i;
    ASSERT_EQ(a[i].weight, b[i].weight) << i;
  }
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) differs = differs || a[i].pose.x != c[i].pose.x;
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace ilm
