// RunStatistics: the monitor's percentiles, stamp matching, latency and gap tracking.
#include <gtest/gtest.h>

#include <limits>

#include "ilm/core/evaluation/run_statistics.hpp"

namespace ilm {
namespace {

TEST(RunStatistics, PercentilesInterpolate) {
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, 3.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0}, 1.0), 2.0);
  const PercentileSummary s = summarize({5.0, 1.0, 3.0});
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_EQ(s.count, 3u);
}

TEST(RunStatistics, MatchesFusedWithTruthAtTheSameStamp) {
  RunStatistics stats;
  stats.add_truth(10.000, Pose2{0.0, 0.0, 0.0});
  stats.add_truth(10.010, Pose2{1.0, 0.0, 0.0});
  // Float noise of the stamp conversion is absorbed by the millisecond rounding.
  stats.add_fused(10.0100000001, Pose2{1.0, 0.3, 0.0}, true, 0, 10.02);
  stats.add_fused(10.000, Pose2{0.0, 0.4, 0.0}, true, 0, 10.03);
  stats.add_fused(10.020, Pose2{9.0, 9.0, 0.0}, true, 0, 10.04);   // no truth: not matched
  stats.add_fused(10.000, Pose2{5.0, 5.0, 0.0}, false, 0, 10.05);  // not localized: ignored
  const AccuracyStats acc = stats.accuracy();
  ASSERT_EQ(acc.count(), 2);
  EXPECT_NEAR(acc.position_rmse(), std::sqrt((0.09 + 0.16) / 2.0), 1e-12);
  EXPECT_NEAR(acc.max_position(), 0.4, 1e-12);
}

TEST(RunStatistics, NonFiniteSamplesAreSkippedAndCounted) {
  RunStatistics stats;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(stats.add_truth(1.0, Pose2{nan, 0.0, 0.0}));
  EXPECT_FALSE(stats.add_fused(1.0, Pose2{0.0, nan, 0.0}, true, 0, 1.0));
  stats.add_solve_time(nan);
  EXPECT_EQ(stats.rejected(), 3u);
  EXPECT_EQ(stats.accuracy().count(), 0);
}

TEST(RunStatistics, LatencyEndsAtTheFirstFusedStateThatIncludesTheFrame) {
  RunStatistics stats;
  stats.add_frame(1, 100.000, 100.005);
  stats.add_frame(2, 100.050, 100.055);
  stats.add_frame(3, 100.060, 100.065);
  stats.add_fused(100.06, Pose2{}, true, 0, 100.060);  // includes none
  stats.add_fused(100.07, Pose2{}, true, 2, 100.070);  // includes 2; 1 was never fused
  stats.add_frame(2, 100.050, 100.080);                // 2 again, after its fused state: ends on arrival
  stats.add_fused(100.08, Pose2{}, true, 3, 100.090);  // includes 3
  const PercentileSummary s = stats.latency_s();
  ASSERT_EQ(s.count, 3u);
  EXPECT_NEAR(s.max, 0.030, 1e-9);  // frame 3: 100.060 -> 100.090
  EXPECT_NEAR(s.p50, 0.030, 1e-9);
  EXPECT_EQ(stats.unfused_frames(), 1u);
}

// The same frames to the fused states' writes (source timestamps): the latency without the hop
// to the monitor; a state without a write time (another vendor's writer) has none.
TEST(RunStatistics, PublishedLatencyEndsAtTheWriteOfTheFusedStateThatIncludesTheFrame) {
  RunStatistics stats;
  stats.add_frame_input_write(1, 100.0005);  // the camera's sample of frame 1, written 0.5 ms after its stamp
  stats.add_frame(1, 100.000, 100.005);
  stats.add_frame(2, 100.050, 100.055);
  stats.add_fused(100.06, Pose2{}, true, 1, 100.012, 100.002);  // frame 1 written 2 ms after its stamp
  stats.add_fused(100.07, Pose2{}, true, 2, 100.070);           // frame 2: no write time
  stats.add_fused(100.08, Pose2{}, true, 4, 100.090, 100.085);  // frame 4 arrives after its state
  stats.add_frame(4, 100.080, 100.095);
  const PercentileSummary published = stats.published_latency_s();
  ASSERT_EQ(published.count, 2u);
  EXPECT_NEAR(published.max, 0.005, 1e-9);  // frame 4: 100.080 -> 100.085
  EXPECT_EQ(stats.latency_s().count, 3u);
  // From the camera sample's write: only frame 1 has one.
  ASSERT_EQ(stats.pipeline_latency_s().count, 1u);
  EXPECT_NEAR(stats.pipeline_latency_s().max, 0.0015, 1e-9);
}

TEST(RunStatistics, AFrameArrivingAfterANewerFusedFrameWasNeverFused) {
  RunStatistics stats;
  stats.add_fused(1.0, Pose2{}, true, 5, 1.00);
  stats.add_frame(4, 0.95, 1.01);  // overtaken: the fused state names frame 5
  stats.add_frame(5, 0.98, 1.02);  // included, arrived late
  EXPECT_EQ(stats.unfused_frames(), 1u);
  ASSERT_EQ(stats.latency_s().count, 1u);
  EXPECT_NEAR(stats.latency_s().max, 0.04, 1e-9);
}

TEST(RunStatistics, TracksTheLongestGapBetweenFusedArrivals) {
  RunStatistics stats;
  stats.add_fused(1.0, Pose2{}, false, 0, 1.00);
  stats.add_fused(1.0, Pose2{}, false, 0, 1.01);
  stats.add_fused(1.0, Pose2{}, false, 0, 1.31);
  stats.add_fused(1.0, Pose2{}, false, 0, 1.32);
  EXPECT_NEAR(stats.max_fused_gap_s(), 0.30, 1e-9);
}

TEST(RunStatistics, TruthAtOrBefore) {
  RunStatistics stats;
  EXPECT_FALSE(stats.truth_at_or_before(5.0));
  stats.add_truth(5.00, Pose2{1.0, 0.0, 0.0});
  stats.add_truth(5.01, Pose2{2.0, 0.0, 0.0});
  EXPECT_FALSE(stats.truth_at_or_before(4.99));
  EXPECT_DOUBLE_EQ(stats.truth_at_or_before(5.005)->x, 1.0);
  EXPECT_DOUBLE_EQ(stats.truth_at_or_before(5.01)->x, 2.0);
  EXPECT_DOUBLE_EQ(stats.truth_at_or_before(9.0)->x, 2.0);
}

TEST(RunStatistics, PendingFramesAreBoundedAndTheDroppedOnesCountAsUnfused) {
  RunStatistics stats;
  for (unsigned long long id = 1; id <= RunStatistics::kMaxPendingFrames + 50; ++id)
    stats.add_frame(id, 1.0, 1.0);
  stats.add_fused(1.0, Pose2{}, true, RunStatistics::kMaxPendingFrames + 50, 2.0);
  EXPECT_EQ(stats.latency_s().count, 1u);
  EXPECT_EQ(stats.unfused_frames(), RunStatistics::kMaxPendingFrames + 49);
}

}  // namespace
}  // namespace ilm
