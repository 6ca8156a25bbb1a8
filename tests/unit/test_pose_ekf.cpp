// The EKF on the paper's motion model (paper, "Filtering"): prediction against closed forms and a
// re-implementation of X_{k+1} = X_k + R3(theta_k) U_k dt, covariance propagation against a
// finite-difference Jacobian, and the gated correction with its reset after repeated rejections.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::make_rng;
using test::random_pose;
using test::uniform;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The paper's discrete motion model, without wrapping the heading.
Eigen::Vector3d motion_model(const Eigen::Vector3d& state, const Odometry& u, double dt) {
  const double c = std::cos(state.z()), s = std::sin(state.z());
  return state +
         Eigen::Vector3d(c * u.v_forward - s * u.v_side, s * u.v_forward + c * u.v_side, u.yaw_rate) * dt;
}

Eigen::Matrix3d finite_difference_jacobian(const Eigen::Vector3d& state, const Odometry& u, double dt) {
  const double h = 1e-6;
  Eigen::Matrix3d jacobian;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d step = Eigen::Vector3d::Unit(k) * h;
    jacobian.col(k) = (motion_model(state + step, u, dt) - motion_model(state - step, u, dt)) / (2.0 * h);
  }
  return jacobian;
}

Eigen::Vector3d as_vector(const Pose2& p) {
  return {p.x, p.y, p.theta};
}

/// A symmetric positive definite covariance with correlations.
Eigen::Matrix3d example_covariance() {
  Eigen::Matrix3d p;
  p << 0.20, 0.05, -0.02,  //
      0.05, 0.30, 0.04,    //
      -0.02, 0.04, 0.10;
  return p;
}

PoseEkf filter_at(const Pose2& pose, const Eigen::Matrix3d& covariance, const EkfConfig& config = {}) {
  PoseEkf ekf(config);
  ekf.reset(pose, covariance);
  return ekf;
}

TEST(PoseEkfPredict, StraightLineMatchesTheClosedForm) {
  const Pose2 start{1.0, 2.0, 0.3};
  const Odometry u{0.4, 0.2, 0.0};
  PoseEkf stepped = filter_at(start, Eigen::Matrix3d::Identity() * 0.1);
  for (int i = 0; i < 100; ++i) stepped.predict(u, 0.01);
  PoseEkf one_call = filter_at(start, Eigen::Matrix3d::Identity() * 0.1);
  one_call.predict(u, 3.0);  // longer than max_prediction_step: split, still exact on a line
  const Eigen::Vector2d velocity_world = start.rotation() * Eigen::Vector2d(u.v_forward, u.v_side);
  const Eigen::Vector2d after_1s = start.translation() + velocity_world,
                        after_3s = start.translation() + 3.0 * velocity_world;
  EXPECT_POSE_NEAR(stepped.pose(), (Pose2{after_1s.x(), after_1s.y(), start.theta}), 1e-12, 1e-12);
  EXPECT_POSE_NEAR(one_call.pose(), (Pose2{after_3s.x(), after_3s.y(), start.theta}), 1e-12, 1e-12);
}

TEST(PoseEkfPredict, PureRotationMatchesTheClosedFormAcrossPi) {
  const Pose2 start{-2.0, 1.5, 3.0};
  PoseEkf ekf = filter_at(start, Eigen::Matrix3d::Identity() * 0.1);
  for (int i = 0; i < 100; ++i) ekf.predict({0.0, 0.0, 0.5}, 0.01);
  EXPECT_EQ(ekf.pose().x, start.x);
  EXPECT_EQ(ekf.pose().y, start.y);
  EXPECT_NEAR(ekf.pose().theta, 3.5 - 2.0 * M_PI, 1e-12);  // wrapped into (-pi, pi]
}

TEST(PoseEkfPredict, ForwardAndYawRateWithSmallStepsFollowTheCircle) {
  const Pose2 start{0.5, -1.0, 0.7};
  const double v = 0.5, omega = 0.5, radius = v / omega, step = 2.5e-4;
  PoseEkf ekf = filter_at(start, Eigen::Matrix3d::Identity() * 0.1);
  const int steps_per_quarter = static_cast<int>(std::lround(M_PI / 2.0 / omega / step));
  for (int quarter = 1; quarter <= 4; ++quarter) {
    for (int i = 0; i < steps_per_quarter; ++i) ekf.predict({v, 0.0, omega}, step);
    const double heading = start.theta + omega * step * quarter * steps_per_quarter;
    const Pose2 expected{start.x + radius * (std::sin(heading) - std::sin(start.theta)),
                         start.y - radius * (std::cos(heading) - std::cos(start.theta)), heading};
    EXPECT_POSE_NEAR(ekf.pose(), expected, 5e-4, 1e-9) << "after " << quarter << " quarter(s)";
  }
}

TEST(PoseEkfPredict, MatchesTheDiscreteModelStepByStep) {
  auto rng = make_rng();
  for (int i = 0; i < 200; ++i) {
    const Pose2 start = random_pose(rng);
    const Odometry u{uniform(rng, -1.0, 1.0), uniform(rng, -0.5, 0.5), uniform(rng, -2.0, 2.0)};
    const double dt = uniform(rng, 1e-3, 0.5);
    PoseEkf ekf = filter_at(start, Eigen::Matrix3d::Identity());
    ekf.predict(u, dt);
    const Eigen::Vector3d expected = motion_model(as_vector(start), u, dt);
    EXPECT_POSE_NEAR(ekf.pose(), (Pose2{expected.x(), expected.y(), expected.z()}), 1e-12, 1e-12) << i;
    EXPECT_LE(std::abs(ekf.pose().theta), M_PI);
  }
}

TEST(PoseEkfPredict, LongGapsAreSplitIntoMaxPredictionSteps) {
  const Odometry u{0.3, -0.1, 0.8};
  PoseEkf one_call = filter_at({1.0, 1.0, -2.0}, example_covariance());
  one_call.predict(u, 2.0);
  PoseEkf four_calls = filter_at({1.0, 1.0, -2.0}, example_covariance());
  for (int i = 0; i < 4; ++i) four_calls.predict(u, 0.5);
  EXPECT_POSE_NEAR(one_call.pose(), four_calls.pose(), 1e-12, 1e-12);
  EXPECT_LE((one_call.covariance() - four_calls.covariance()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PoseEkfPredict, CovarianceUsesTheFiniteDifferenceJacobian) {
  auto rng = make_rng();
  EkfConfig noiseless;
  noiseless.position_noise_density = noiseless.heading_noise_density = 0.0;
  const EkfConfig noisy;  // default densities
  for (int i = 0; i < 100; ++i) {
    const Pose2 start = random_pose(rng);
    const Odometry u{uniform(rng, -1.0, 1.0), uniform(rng, -0.5, 0.5), uniform(rng, -2.0, 2.0)};
    const double dt = uniform(rng, 0.01, 0.5);
    const Eigen::Matrix3d f = finite_difference_jacobian(as_vector(start), u, dt);
    const Eigen::Matrix3d propagated = f * example_covariance() * f.transpose();
    const Eigen::Vector3d q_diagonal(noisy.position_noise_density * dt, noisy.position_noise_density * dt,
                                     noisy.heading_noise_density * dt);
    PoseEkf without_q = filter_at(start, example_covariance(), noiseless);
    without_q.predict(u, dt);
    PoseEkf with_q = filter_at(start, example_covariance(), noisy);
    with_q.predict(u, dt);
    EXPECT_LE((without_q.covariance() - propagated).cwiseAbs().maxCoeff(), 1e-8) << i;
    const Eigen::Matrix3d expected_with_q = propagated + Eigen::Matrix3d(q_diagonal.asDiagonal());
    EXPECT_LE((with_q.covariance() - expected_with_q).cwiseAbs().maxCoeff(), 1e-8) << i;
  }
}

TEST(PoseEkfPredict, IgnoresBadInputsAndUninitializedFilters) {
  PoseEkf fresh;
  EXPECT_NO_THROW(fresh.predict({1.0, 0.0, 0.0}, 0.1));
  EXPECT_FALSE(fresh.initialized());
  const Pose2 start{1.0, -1.0, 0.5};
  PoseEkf ekf = filter_at(start, example_covariance());
  const Odometry good{0.5, 0.0, 0.1};
  for (const Odometry& bad : {Odometry{kNaN, 0.0, 0.0}, Odometry{0.0, kInf, 0.0}, Odometry{0.0, 0.0, -kInf}})
    ekf.predict(bad, 0.1);
  for (double bad_dt : {0.0, -0.1, kNaN, kInf, -kInf}) ekf.predict(good, bad_dt);
  EXPECT_EQ(as_vector(ekf.pose()), as_vector(start));
  EXPECT_EQ(ekf.covariance(), example_covariance());
}

TEST(PoseEkfCorrect, MeasurementEqualToTheStateKeepsItAndShrinksCovariance) {
  const Pose2 state{2.0, -1.0, 1.2};
  PoseEkf ekf = filter_at(state, example_covariance());
  EXPECT_EQ(ekf.correct(state, example_covariance()), CorrectionOutcome::Applied);
  EXPECT_POSE_NEAR(ekf.pose(), state, 1e-12, 1e-12);
  // Equal prior and measurement covariance: the information doubles.
  EXPECT_LE((ekf.covariance() - example_covariance() / 2.0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(ekf.last_mahalanobis_sq(), 0.0, 1e-12);
}

TEST(PoseEkfCorrect, EqualCovariancesGiveTheMidpoint) {
  PoseEkf ekf = filter_at({1.0, 1.0, 0.2}, example_covariance());
  EXPECT_EQ(ekf.correct({1.4, 0.8, 0.3}, example_covariance()), CorrectionOutcome::Applied);
  EXPECT_POSE_NEAR(ekf.pose(), (Pose2{1.2, 0.9, 0.25}), 1e-12, 1e-12);
}

TEST(PoseEkfCorrect, InnovationWrapsAcrossPi) {
  PoseEkf ekf = filter_at({0.0, 0.0, M_PI - 0.05}, Eigen::Matrix3d::Identity() * 0.01);
  EXPECT_EQ(ekf.correct({0.0, 0.0, -M_PI + 0.05}, Eigen::Matrix3d::Identity() * 0.01),
            CorrectionOutcome::Applied);
  EXPECT_NEAR(ekf.last_mahalanobis_sq(), 0.1 * 0.1 / 0.02, 1e-9);
  EXPECT_POSE_NEAR(ekf.pose(), (Pose2{0.0, 0.0, M_PI}), 1e-12, 1e-9);
  EXPECT_LE(std::abs(ekf.pose().theta), M_PI);
}

TEST(PoseEkfCorrect, FarMeasurementIsGatedAndChangesNothing) {
  const Pose2 state{0.0, 0.0, 0.0};
  PoseEkf ekf = filter_at(state, Eigen::Matrix3d::Identity() * 0.01);
  EXPECT_EQ(ekf.correct({3.0, -2.0, 1.0}, Eigen::Matrix3d::Identity() * 0.01), CorrectionOutcome::Gated);
  EXPECT_GT(ekf.last_mahalanobis_sq(), EkfConfig{}.mahalanobis_gate);
  EXPECT_EQ(as_vector(ekf.pose()), as_vector(state));
  EXPECT_EQ(ekf.covariance(), Eigen::Matrix3d(Eigen::Matrix3d::Identity() * 0.01));
}

TEST(PoseEkfCorrect, ResetsToTheMeasurementAfterTheConfiguredRejections) {
  EkfConfig config;
  config.reset_after_rejections = 3;
  PoseEkf ekf = filter_at({0.0, 0.0, 0.0}, Eigen::Matrix3d::Identity() * 0.01, config);
  const Pose2 far{4.0, 3.0, -2.0};
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 0.02;
  for (int i = 0; i < config.reset_after_rejections; ++i)
    EXPECT_EQ(ekf.correct(far, r), CorrectionOutcome::Gated) << "rejection " << i + 1;
  EXPECT_EQ(ekf.correct(far, r), CorrectionOutcome::Reset);
  EXPECT_EQ(as_vector(ekf.pose()), as_vector(far));
  EXPECT_EQ(ekf.covariance(), r);
  EXPECT_EQ(ekf.correct(far, r), CorrectionOutcome::Applied);
}

TEST(PoseEkfCorrect, AnAcceptedMeasurementRestartsTheRejectionCount) {
  EkfConfig config;
  config.reset_after_rejections = 3;
  const Pose2 state{0.0, 0.0, 0.0}, far{4.0, 3.0, -2.0};
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 0.01;
  PoseEkf ekf = filter_at(state, r, config);
  // Fewer rejections in a row than the limit, then an accepted one: never a reset.
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < config.reset_after_rejections - 1; ++i)
      EXPECT_EQ(ekf.correct(far, r), CorrectionOutcome::Gated) << "round " << round;
    EXPECT_EQ(ekf.correct(state, r), CorrectionOutcome::Applied) << "round " << round;
  }
}

TEST(PoseEkfCorrect, ZeroGateDisablesGating) {
  EkfConfig config;
  config.mahalanobis_gate = 0.0;
  PoseEkf ekf = filter_at({0.0, 0.0, 0.0}, Eigen::Matrix3d::Identity() * 0.01, config);
  EXPECT_EQ(ekf.correct({4.0, 3.0, -2.0}, Eigen::Matrix3d::Identity() * 0.01), CorrectionOutcome::Applied);
  EXPECT_POSE_NEAR(ekf.pose(), (Pose2{2.0, 1.5, -1.0}), 1e-12, 1e-12);
}

TEST(PoseEkfCorrect, NonFiniteInputsAreInvalidAndChangeNothing) {
  const Pose2 state{1.0, 2.0, -0.5};
  PoseEkf ekf = filter_at(state, example_covariance());
  const Eigen::Matrix3d r = example_covariance();
  Eigen::Matrix3d bad_r = r;
  bad_r(1, 2) = kNaN;
  Eigen::Matrix3d inf_r = r;
  inf_r(0, 0) = kInf;
  CorrectionOutcome outcome = CorrectionOutcome::Applied;
  for (const Pose2& z : {Pose2{kNaN, 2.0, 0.0}, Pose2{1.0, kInf, 0.0}, Pose2{1.0, 2.0, -kInf}}) {
    EXPECT_NO_THROW(outcome = ekf.correct(z, r));
    EXPECT_EQ(outcome, CorrectionOutcome::Invalid);
  }
  EXPECT_EQ(ekf.correct(state, bad_r), CorrectionOutcome::Invalid);
  EXPECT_EQ(ekf.correct(state, inf_r), CorrectionOutcome::Invalid);
  EXPECT_EQ(as_vector(ekf.pose()), as_vector(state));
  EXPECT_EQ(ekf.covariance(), example_covariance());
  PoseEkf fresh;
  EXPECT_EQ(fresh.correct({kNaN, 0.0, 0.0}, r), CorrectionOutcome::Invalid);
  EXPECT_FALSE(fresh.initialized());
}

}  // namespace
}  // namespace ilm
