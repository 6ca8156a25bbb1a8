// EkfFusion's own case (the PoseFusion contract both filters pass: test_pose_fusion_contract.cpp):
// estimates delivered late give, to rounding, what a plain PoseEkf fed every event in stamp order
// gives (the oracle below), so the replay is the filter of the paper's "Filtering" and not another.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "fusion_test_helpers.hpp"
#include "ilm/core/fusion/ekf_fusion.hpp"

namespace ilm {
namespace {

using test::WalkEvent;

const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();

/// The oracle: a plain PoseEkf fed the events in stamp order (zero-order hold odometry; an
/// estimate after odometry of the same stamp).
Pose2 stamp_order_filter(std::vector<WalkEvent> events, Eigen::Matrix3d* covariance) {
  std::stable_sort(events.begin(), events.end(),
                   [](const WalkEvent& a, const WalkEvent& b) { return a.t < b.t; });
  PoseEkf ekf;
  Odometry u;
  bool have_u = false;
  double t_prev = 0.0;
  for (const WalkEvent& e : events) {
    if (have_u) ekf.predict(u, e.t - t_prev);
    t_prev = e.t;
    if (e.is_estimate) {
      ekf.correct(e.z, kR);
    } else {
      u = e.u;
      have_u = true;
    }
  }
  *covariance = ekf.covariance();
  return ekf.pose();
}

TEST(EkfFusion, LateEstimatesGiveWhatAPlainEkfFedInStampOrderGives) {
  const auto events = test::curving_walk(3.0, 0.05, 0.1);
  Eigen::Matrix3d expected_cov;
  const Pose2 expected = stamp_order_filter(events, &expected_cov);
  EkfFusion fusion;
  EXPECT_EQ(test::deliver_late(fusion, events, 0.3, kR), 0);
  ASSERT_TRUE(fusion.initialized());
  EXPECT_POSE_NEAR(fusion.pose(), expected, 1e-9, 1e-9);
  EXPECT_LT((fusion.covariance() - expected_cov).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(fusion.last_replayed(), 1u) << "the last estimate should have been replayed";
}

}  // namespace
}  // namespace ilm
