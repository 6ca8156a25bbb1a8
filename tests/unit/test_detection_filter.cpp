// The perception adapter's filter: the camera transform against hand-computed points, every drop
// reason on its own, the frame-order rules, a reused output buffer (no allocation per frame), and
// the points' covariances kept (turned with the camera for camera-frame input).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ilm/core/tracking/detection_filter.hpp"

namespace ilm {
namespace {

Observation obs(double x, double y, double confidence = 1.0, LandmarkType type = LandmarkType::L) {
  return {type, {x, y}, confidence};
}

std::size_t count(const DetectionFilterResult& r, DetectionDrop reason) {
  return r.dropped[static_cast<std::size_t>(reason)];
}

TEST(DetectionFilter, DefaultConfigIsValidAndKeepsPlausibleDetections) {
  const DetectionFilterConfig config;
  EXPECT_EQ(config.validate(), "");
  DetectionFilter f(config);
  const auto& r =
      f.filter(1.0, {obs(1.0, 2.0, 0.5, LandmarkType::T), obs(-3.0, 0.5)}, DetectionFrame::Camera);
  ASSERT_EQ(r.status, FrameStatus::Accepted);
  ASSERT_EQ(r.kept.size(), 2u);
  EXPECT_EQ(r.kept[0].type, LandmarkType::T);
  EXPECT_DOUBLE_EQ(r.kept[0].p_body.x(), 1.0);
  EXPECT_DOUBLE_EQ(r.kept[0].p_body.y(), 2.0);
  EXPECT_DOUBLE_EQ(r.kept[0].confidence, 0.5);
}

TEST(DetectionFilter, CameraFrameIsTransformedIntoTheBodyFrame) {
  DetectionFilterConfig config;
  config.T_body_camera = {0.1, -0.05, 0.2};  // 10 cm forward, 5 cm right, yawed 0.2 rad left
  DetectionFilter f(config);
  // Oracle: p_body = R(yaw) p_camera + t, written out by hand.
  const double px = 2.0, py = 1.0, c = std::cos(0.2), s = std::sin(0.2);
  const auto& r = f.filter(1.0, {obs(px, py)}, DetectionFrame::Camera);
  ASSERT_EQ(r.kept.size(), 1u);
  EXPECT_NEAR(r.kept[0].p_body.x(), c * px - s * py + 0.1, 1e-12);
  EXPECT_NEAR(r.kept[0].p_body.y(), s * px + c * py - 0.05, 1e-12);
  // Body-frame input (a replayed log) is passed through untransformed.
  const auto& b = f.filter(2.0, {obs(px, py)}, DetectionFrame::Body);
  ASSERT_EQ(b.kept.size(), 1u);
  EXPECT_DOUBLE_EQ(b.kept[0].p_body.x(), px);
  EXPECT_DOUBLE_EQ(b.kept[0].p_body.y(), py);
}

TEST(DetectionFilter, EveryDropReasonIsCountedOnItsOwn) {
  DetectionFilterConfig config;
  config.min_confidence = 0.3;
  config.min_range = 0.5;
  config.max_range = 8.0;
  DetectionFilter f(config);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Observation> frame = {
      obs(1.0, 1.0),                                     // kept
      obs(1.0, 1.0, 1.0, static_cast<LandmarkType>(9)),  // unknown_type
      obs(nan, 1.0),                                     // non_finite
      obs(1.0, inf),                                     // non_finite
      obs(25.0, 0.0),                                    // out_of_bounds
      obs(1.0, -20.5),                                   // out_of_bounds
      obs(1.0, 1.0, nan),                                // bad_confidence
      obs(1.0, 1.0, 1.5),                                // bad_confidence
      obs(1.0, 1.0, -0.1),                               // bad_confidence
      obs(1.0, 1.0, 0.2),                                // low_confidence
      obs(0.2, 0.1),                                     // out_of_range: too near
      obs(9.0, 0.0),                                     // out_of_range: too far
      obs(2.0, 0.0, 0.3),                                // kept: min_confidence is inclusive
  };
  const auto& r = f.filter(1.0, frame, DetectionFrame::Camera);
  ASSERT_EQ(r.status, FrameStatus::Accepted);
  EXPECT_EQ(r.kept.size(), 2u);
  EXPECT_EQ(count(r, DetectionDrop::UnknownType), 1u);
  EXPECT_EQ(count(r, DetectionDrop::NonFinite), 2u);
  EXPECT_EQ(count(r, DetectionDrop::OutOfBounds), 2u);
  EXPECT_EQ(count(r, DetectionDrop::BadConfidence), 3u);
  EXPECT_EQ(count(r, DetectionDrop::LowConfidence), 1u);
  EXPECT_EQ(count(r, DetectionDrop::OutOfRange), 2u);
  EXPECT_EQ(count(r, DetectionDrop::Overflow), 0u);
  EXPECT_EQ(f.totals().dropped_detections(), 11u);
  for (const auto& o : r.kept) EXPECT_TRUE(std::isfinite(o.p_body.x()) && std::isfinite(o.p_body.y()));
}

Observation with_covariance(double x, double y, const Eigen::Matrix2d& covariance) {
  Observation o = obs(x, y);
  o.covariance = covariance;
  return o;
}

TEST(DetectionFilter, CovariancesAreKeptAndTurnedWithTheCamera) {
  Eigen::Matrix2d c;
  c << 0.04, 0.01, 0.01, 0.09;
  DetectionFilter body{DetectionFilterConfig{}};
  const auto& kept = body.filter(1.0, {with_covariance(2.0, 1.0, c), obs(1.0, 0.0)}, DetectionFrame::Body);
  ASSERT_EQ(kept.kept.size(), 2u);
  EXPECT_EQ(kept.kept[0].covariance, c);
  EXPECT_FALSE(kept.kept[1].has_covariance()) << "no covariance stays none";

  DetectionFilterConfig config;
  config.T_body_camera = {0.1, 0.0, M_PI / 2};  // yawed a quarter turn left: camera x is body y
  DetectionFilter camera(config);
  const auto& turned = camera.filter(1.0, {with_covariance(2.0, 1.0, c)}, DetectionFrame::Camera);
  ASSERT_EQ(turned.kept.size(), 1u);
  // The camera's x variance (0.04) is the body's y variance, and the correlation changes sign.
  EXPECT_NEAR(turned.kept[0].covariance(0, 0), 0.09, 1e-12);
  EXPECT_NEAR(turned.kept[0].covariance(1, 1), 0.04, 1e-12);
  EXPECT_NEAR(turned.kept[0].covariance(0, 1), -0.01, 1e-12);
  EXPECT_NEAR(turned.kept[0].covariance(1, 0), -0.01, 1e-12);
}

TEST(DetectionFilter, AMalformedCovarianceIsDropped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DetectionFilter f{DetectionFilterConfig{}};
  Eigen::Matrix2d not_finite, negative, fine;
  not_finite << 0.01, nan, nan, 0.01;
  negative << -0.01, 0.0, 0.0, 0.01;
  fine << 0.01, 0.0, 0.0, 0.01;
  const auto& r = f.filter(1.0,
                           {with_covariance(1.0, 1.0, not_finite), with_covariance(1.0, 1.0, negative),
                            with_covariance(1.0, 1.0, fine)},
                           DetectionFrame::Body);
  EXPECT_EQ(count(r, DetectionDrop::BadCovariance), 2u);
  ASSERT_EQ(r.kept.size(), 1u);
  EXPECT_EQ(r.kept[0].covariance, fine);
  EXPECT_STREQ(to_string(DetectionDrop::BadCovariance), "bad_covariance");
}

TEST(DetectionFilter, RangeIsMeasuredInTheBodyFrame) {
  DetectionFilterConfig config;
  config.T_body_camera = {1.0, 0.0, 0.0};  // camera 1 m ahead of the body origin
  config.max_range = 3.0;
  DetectionFilter f(config);
  // 2.5 m from the camera is 3.5 m from the body: too far; 1.5 m from the camera is 2.5 m: kept.
  const auto& r = f.filter(1.0, {obs(2.5, 0.0), obs(1.5, 0.0)}, DetectionFrame::Camera);
  ASSERT_EQ(r.kept.size(), 1u);
  EXPECT_DOUBLE_EQ(r.kept[0].p_body.x(), 2.5);
  EXPECT_EQ(count(r, DetectionDrop::OutOfRange), 1u);
}

TEST(DetectionFilter, BackwardsAndStaleFramesAreDroppedWhole) {
  DetectionFilterConfig config;
  config.max_age = 0.5;
  DetectionFilter f(config);
  EXPECT_EQ(f.filter(10.0, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Accepted);
  EXPECT_EQ(f.filter(10.0, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Accepted);  // same stamp
  const auto& back = f.filter(9.8, {obs(1, 1)}, DetectionFrame::Camera);
  EXPECT_EQ(back.status, FrameStatus::Backwards);
  EXPECT_TRUE(back.kept.empty());
  EXPECT_EQ(f.filter(9.0, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Stale);
  EXPECT_EQ(f.filter(std::nan(""), {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Stale);
  // A dropped frame does not move the newest time: 9.9 is still behind 10.0.
  EXPECT_EQ(f.filter(9.9, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Backwards);
  EXPECT_EQ(f.filter(10.1, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Accepted);
  EXPECT_EQ(f.totals().frames_accepted, 3u);
  EXPECT_EQ(f.totals().frames_backwards, 2u);
  EXPECT_EQ(f.totals().frames_stale, 2u);
  EXPECT_EQ(f.totals().dropped_frames(), 4u);
  EXPECT_EQ(f.totals().dropped_detections(), 0u) << "detections of dropped frames are not double counted";
}

// One frame stamped far ahead (a corrupt stamp), or the clock stepped back: the current frames are
// stale against the newest stamp, but they advance among themselves. Once they span more than
// max_age they are the timeline again; the filter is blind for max_age at most, not for good.
TEST(DetectionFilter, StaleFramesThatAdvanceForMoreThanMaxAgeRestartTheTimeline) {
  for (const double newest : {2.2e9, 15.0}) {  // a frame in 2038; the clock 5 s back from 15 s
    DetectionFilterConfig config;
    config.max_age = 0.5;
    DetectionFilter f(config);
    EXPECT_EQ(f.filter(9.0, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Accepted);
    EXPECT_EQ(f.filter(newest, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Accepted);
    int stale = 0;
    double t = 10.0;  // steps of 1/16 s, exact in binary
    for (; f.filter(t, {obs(1, 1)}, DetectionFrame::Camera).status == FrameStatus::Stale; t += 0.0625)
      ++stale;
    SCOPED_TRACE(newest);
    EXPECT_EQ(stale, 9);  // 10.0 to 10.5: a span of 0.5 s, not more than max_age
    EXPECT_EQ(f.totals().timeline_restarts, 1u);
    EXPECT_EQ(f.filter(t + 0.0625, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Accepted);
    EXPECT_EQ(f.filter(t - 0.1, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Backwards);
  }
}

// Reordered or repeated old frames do not advance: they stay stale however many arrive.
TEST(DetectionFilter, OldFramesThatDoNotAdvanceStayStale) {
  DetectionFilterConfig config;
  config.max_age = 0.5;
  DetectionFilter f(config);
  EXPECT_EQ(f.filter(10.0, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Accepted);
  for (int i = 0; i < 100; ++i) {
    const double t = 8.0 + 0.2 * (i % 3);  // 8.0, 8.2, 8.4, 8.0, ...: in order they span 0.4 s at most
    EXPECT_EQ(f.filter(t, {obs(1, 1)}, DetectionFrame::Camera).status, FrameStatus::Stale) << i;
  }
  EXPECT_EQ(f.totals().timeline_restarts, 0u);
}

TEST(DetectionFilter, OversizedFramesOverflowWithoutReallocating) {
  DetectionFilterConfig config;
  config.max_detections = 4;
  DetectionFilter f(config);
  const std::vector<Observation> big(6, obs(1.0, 1.0));
  const auto& r = f.filter(1.0, big, DetectionFrame::Body);
  EXPECT_EQ(r.kept.size(), 4u);
  EXPECT_EQ(count(r, DetectionDrop::Overflow), 2u);
}

TEST(DetectionFilter, ReusesItsOutputBufferFrameAfterFrame) {
  DetectionFilter f{DetectionFilterConfig{}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-25.0, 25.0), conf(-0.2, 1.2);
  const Observation* data = nullptr;
  for (int k = 0; k < 200; ++k) {
    std::vector<Observation> frame(static_cast<std::size_t>(k % 257));
    for (auto& o : frame) o = obs(coord(rng), coord(rng), conf(rng));
    const auto& r = f.filter(k, frame, DetectionFrame::Camera);
    if (data == nullptr) data = r.kept.data();
    EXPECT_EQ(r.kept.data(), data) << "the output was reallocated at frame " << k;
    std::size_t dropped = 0;
    for (const auto n : r.dropped) dropped += n;
    EXPECT_EQ(r.kept.size() + dropped, frame.size()) << "every detection is kept or counted once";
  }
}

TEST(DetectionFilter, ValidateNamesTheBadMember) {
  DetectionFilterConfig c;
  c.max_range = c.min_range;
  EXPECT_EQ(c.validate().rfind("max_range:", 0), 0u) << c.validate();
  c = {};
  c.min_confidence = 1.5;
  EXPECT_EQ(c.validate().rfind("min_confidence:", 0), 0u) << c.validate();
  c = {};
  c.max_age = 0.0;
  EXPECT_EQ(c.validate().rfind("max_age:", 0), 0u) << c.validate();
  c = {};
  c.T_body_camera.theta = std::nan("");
  EXPECT_EQ(c.validate().rfind("camera:", 0), 0u) << c.validate();
}

}  // namespace
}  // namespace ilm
