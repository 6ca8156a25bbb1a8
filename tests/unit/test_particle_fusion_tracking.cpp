// ParticleFusion against EkfFusion on the simulator's trajectories (paper, "Simulation" and
// "Field Test" shapes): odometry at 100 Hz with the paper's drift (uniform +-0.02 m, +-0.02 rad per
// 10 ms), 20 Hz frames with the paper's +-0.5 m detection noise localized by the iterative solver
// from a tracker-like guess, each estimate delivered 60 ms late with its covariance. Both filters
// get the identical stream; the particle filter's position RMSE must stay within 20 % of the EKF's.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "fusion_test_helpers.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/core/fusion/ekf_fusion.hpp"
#include "ilm/core/fusion/particle_fusion.hpp"
#include "ilm/sim/camera.hpp"
#include "ilm/sim/odometry.hpp"
#include "ilm/sim/trajectory.hpp"

namespace ilm {
namespace {

using test::adult_map;

struct Stream {
  struct Estimate {
    double t;
    Pose2 z;
    Eigen::Matrix3d r;
  };
  std::vector<test::WalkEvent> odometry;  ///< with the truth at each stamp
  std::vector<Estimate> estimates;
};

/// One lap of `shape` (entering from the touch line). Each frame is solved from the true pose
/// moved by uniform +-0.3 m and +-0.1 rad (what a tracker's prior is off by); only Ok fits count.
Stream simulate(sim::TrajectoryShape shape, unsigned seed) {
  const sim::Trajectory trajectory = sim::Trajectory::make(shape, adult_map().dimensions(), {});
  IterativeSolver solver(adult_map(), IlmConfig{});
  std::mt19937 rng(seed);
  Stream stream;
  const double duration = trajectory.entry_duration() + trajectory.lap_duration();
  for (int step = 0; step * 0.01 < duration; ++step) {
    const double t = step * 0.01;
    const sim::TrajectorySample truth = trajectory.at(t);
    stream.odometry.push_back({t, false, sim::noisy_odometry(truth.velocity, 0.01, {}, rng), {}, truth.pose});
    if (step % 5 != 0) continue;
    const auto observations = sim::observations_of(sim::observe(adult_map(), truth.pose, {}, {}, rng));
    const Pose2 guess{truth.pose.x + test::uniform(rng, -0.3, 0.3),
                      truth.pose.y + test::uniform(rng, -0.3, 0.3),
                      wrap_angle(truth.pose.theta + test::uniform(rng, -0.1, 0.1))};
    const SolveResult result = solver.solve(observations, guess);
    if (result.ok()) stream.estimates.push_back({t, result.pose, result.covariance});
  }
  return stream;
}

/// Feeds the stream with every estimate `delay` seconds late; the error of pose() at every frame
/// time (every fifth odometry sample) once initialized.
AccuracyStats run(PoseFusion& fusion, const Stream& stream, double delay, int& applied) {
  AccuracyStats error;
  std::size_t next = 0;
  applied = 0;
  for (std::size_t k = 0; k < stream.odometry.size(); ++k) {
    const test::WalkEvent& o = stream.odometry[k];
    fusion.add_odometry(o.t, o.u);
    for (; next < stream.estimates.size() && stream.estimates[next].t + delay <= o.t + 1e-9; ++next) {
      const auto& e = stream.estimates[next];
      applied += fusion.add_estimate(e.t, e.z, e.r) == FusionOutcome::Applied ? 1 : 0;
    }
    if (k % 5 == 0 && fusion.initialized()) error.add(fusion.pose(), o.truth);
  }
  return error;
}

class ParticleFusionOnTrajectories : public ::testing::TestWithParam<const char*> {};

TEST_P(ParticleFusionOnTrajectories, PositionRmseWithinTwentyPercentOfTheEkf) {
  const auto shape = sim::trajectory_shape_from_string(GetParam());
  ASSERT_TRUE(shape.has_value());
  const Stream stream = simulate(*shape, 17);
  ASSERT_GT(stream.estimates.size(), 200u);
  EkfFusion ekf;
  ParticleFusion pf;
  int ekf_applied = 0, pf_applied = 0;
  const AccuracyStats e = run(ekf, stream, 0.06, ekf_applied);
  const AccuracyStats p = run(pf, stream, 0.06, pf_applied);
  std::printf(
      "%s: %zu estimates; EKF position RMSE %.3f m (max %.3f), heading %.2f deg, %d applied; "
      "PF %.3f m (max %.3f), heading %.2f deg, %d applied\n",
      GetParam(), stream.estimates.size(), e.position_rmse(), e.max_position(),
      e.heading_rmse() * 180.0 / M_PI, ekf_applied, p.position_rmse(), p.max_position(),
      p.heading_rmse() * 180.0 / M_PI, pf_applied);
  RecordProperty("ekf_position_rmse_m", std::to_string(e.position_rmse()));
  RecordProperty("pf_position_rmse_m", std::to_string(p.position_rmse()));
  EXPECT_GT(p.count(), e.count() * 95 / 100);
  EXPECT_LT(p.position_rmse(), 1.2 * e.position_rmse());
  EXPECT_LT(p.heading_rmse(), 1.2 * e.heading_rmse() + 0.005);
  EXPECT_GT(pf_applied, ekf_applied * 9 / 10) << "the particle filter gates far more than the EKF";
  // Sanity: fusion beats the single frames (the paper's 0.25-0.35 m) by far.
  EXPECT_LT(e.position_rmse(), 0.2);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ParticleFusionOnTrajectories,
                         ::testing::Values("rectangle", "c", "x", "zigzag"),
                         [](const auto& test_info) { return std::string(test_info.param); });

TEST(ParticleFusionOnTrajectories, SyntheticGaussianEstimatesOnACurvingWalk) {
  // Estimates with known noise (uniform +-0.2 m, +-0.04 rad, given as their covariance) and noisy
  // odometry: both filters are fed the same late stream; the same 20 % bound.
  const auto events = test::curving_walk(20.0, 0.1, 0.2, 5);
  const Eigen::Matrix3d r = Eigen::Vector3d(0.04 / 3.0, 0.04 / 3.0, 0.0016 / 3.0).asDiagonal();
  EkfFusion ekf;
  ParticleFusion pf;
  AccuracyStats e, p;
  test::deliver_late(ekf, events, 0.1, r, [&](const test::WalkEvent& o) {
    if (o.t > 1.0) e.add(ekf.pose(), o.truth);
  });
  test::deliver_late(pf, events, 0.1, r, [&](const test::WalkEvent& o) {
    if (o.t > 1.0) p.add(pf.pose(), o.truth);
  });
  std::printf("curving walk: EKF position RMSE %.3f m, PF %.3f m\n", e.position_rmse(), p.position_rmse());
  EXPECT_LT(p.position_rmse(), 1.2 * e.position_rmse());
}

}  // namespace
}  // namespace ilm
