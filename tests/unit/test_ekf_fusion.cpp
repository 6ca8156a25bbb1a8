// EkfFusion's own case (the PoseFusion contract both filters pass: test_pose_fusion_contract.cpp):
// estimates delivered late give, to rounding, what a plain PoseEkf fed every event in stamp order
// gives (test::stamp_order_ekf, the oracle), so the replay is the filter of the paper's "Filtering" and not
// another.
#include <gtest/gtest.h>

#include "fusion_test_helpers.hpp"
#include "ilm/core/fusion/ekf_fusion.hpp"

namespace ilm {
namespace {

const Eigen::Matrix3d kR = Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal();

TEST(EkfFusion, LateEstimatesGiveWhatAPlainEkfFedInStampOrderGives) {
  const auto events = test::curving_walk(3.0, 0.05, 0.1);
  const PoseEkf oracle = test::stamp_order_ekf(events, kR);
  EkfFusion fusion;
  EXPECT_EQ(test::deliver_late(fusion, events, 0.3, kR), 0);
  ASSERT_TRUE(fusion.initialized());
  EXPECT_POSE_NEAR(fusion.pose(), oracle.pose(), 1e-9, 1e-9);
  EXPECT_LT((fusion.covariance() - oracle.covariance()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(fusion.last_replayed(), 1u) << "the last estimate should have been replayed";
}

}  // namespace
}  // namespace ilm
