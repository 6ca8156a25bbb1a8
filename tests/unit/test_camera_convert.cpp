// The camera_detections IDL type and the camera library's CameraFrame (ilm_dds_camera): a frame
// survives the round trip field for field, whole pose or head and torso angles; every kind of
// malformed sample from the wire gets its fault (empty model, implausible intrinsics, unknown
// distortion model, non-finite pose or angles), and a pixel's own faults are left to the pixel.
// And the landmarks' point covariance (LandmarkDetection.covariance) both ways.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ilm/dds/camera_convert.hpp"
#include "ilm/dds/convert.hpp"

namespace ilm {
namespace {

camera::CameraFrame sample_frame(bool whole_pose) {
  camera::CameraFrame f;
  camera::Intrinsics c;
  c.fx = 460.0, c.fy = 461.0, c.cx = 319.5, c.cy = 239.5, c.width = 640, c.height = 480;
  c.model = camera::DistortionModel::Equidistant;
  c.distortion = {0.03, -0.008, 0.001, 0.0, 0.0};
  f.intrinsics = c;
  if (whole_pose) f.camera_pose = camera::CameraPose{0.05, -0.01, 1.25, 0.01, 0.4, -0.3};
  f.head = {0.3, 0.45};
  f.torso = {0.02, -0.01};
  f.pixels = {{LandmarkType::T, {301.5, 377.0}, 0.9}, {LandmarkType::GoalPost, {10.25, 470.5}, 1.0}};
  return f;
}

TEST(CameraConvert, AFrameSurvivesTheRoundTrip) {
  for (const bool whole : {true, false}) {
    const camera::CameraFrame in = sample_frame(whole);
    const msg::CameraDetections s = dds::to_msg(in, "robot7", dds::to_stamp(12.5), 42, "head");
    EXPECT_EQ(s.robot_id(), "robot7");
    EXPECT_EQ(s.frame_id(), 42u);
    EXPECT_EQ(s.camera_id(), "head");
    EXPECT_EQ(s.has_camera_pose(), whole);
    camera::CameraFrame out;
    ASSERT_FALSE(dds::from_msg(s, out).has_value());
    ASSERT_TRUE(out.intrinsics);
    EXPECT_EQ(out.intrinsics->fx, 460.0);
    EXPECT_EQ(out.intrinsics->fy, 461.0);
    EXPECT_EQ(out.intrinsics->width, 640);
    EXPECT_EQ(out.intrinsics->model, camera::DistortionModel::Equidistant);
    EXPECT_EQ(out.intrinsics->distortion, in.intrinsics->distortion);
    EXPECT_EQ(out.camera_pose.has_value(), whole);
    if (whole) {
      EXPECT_EQ(out.camera_pose->z, 1.25);
      EXPECT_EQ(out.camera_pose->yaw, -0.3);
    } else {
      EXPECT_EQ(out.head.pitch, 0.45);
      EXPECT_EQ(out.torso.roll, 0.02);
    }
    ASSERT_EQ(out.pixels.size(), 2u);
    EXPECT_EQ(out.pixels[1].type, LandmarkType::GoalPost);
    EXPECT_EQ(out.pixels[1].pixel, Eigen::Vector2d(10.25, 470.5));
    EXPECT_EQ(out.pixels[0].confidence, 0.9);
  }
}

dds::CameraSampleFault fault_of(const msg::CameraDetections& s) {
  camera::CameraFrame out;
  const auto error = dds::from_msg(s, out);
  EXPECT_TRUE(error.has_value()) << "a malformed sample was taken";
  return error ? error->fault : dds::CameraSampleFault::Count;
}

TEST(CameraConvert, EveryMalformedSampleGetsItsFault) {
  using dds::CameraSampleFault;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const msg::CameraDetections good = dds::to_msg(sample_frame(true), "robot1", dds::to_stamp(1.0), 1, "");
  const auto changed = [&](auto change) {
    msg::CameraDetections s = good;
    change(s);
    return fault_of(s);
  };
  EXPECT_EQ(changed([](auto& s) { s.camera(msg::CameraModel{}); }), CameraSampleFault::NoModel);
  EXPECT_EQ(changed([&](auto& s) { s.camera().fx(nan); }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().fy(-460.0); }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().fx(1e-300); }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().fx(1e9); }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().width(0); }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().height(100000); }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().cx(-5000.0); }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().distortion()[2] = 1e300; }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([&](auto& s) { s.camera().distortion()[0] = nan; }), CameraSampleFault::BadModel);
  EXPECT_EQ(changed([](auto& s) { s.camera().distortion_model(static_cast<msg::DistortionModel>(7)); }),
            CameraSampleFault::BadModel);
  EXPECT_EQ(changed([&](auto& s) { s.camera_pose().pitch(nan); }), CameraSampleFault::BadPose);
  EXPECT_EQ(changed([](auto& s) { s.camera_pose().z(std::numeric_limits<double>::infinity()); }),
            CameraSampleFault::BadPose);
  EXPECT_EQ(changed([&](auto& s) {
              s.has_camera_pose(false);
              s.head_torso().torso_roll(nan);
            }),
            CameraSampleFault::BadPose);
  // NaN head angles while the whole pose is used: ignored, not the frame's fault.
  msg::CameraDetections unused = good;
  unused.head_torso().head_yaw(nan);
  camera::CameraFrame out;
  EXPECT_FALSE(dds::from_msg(unused, out).has_value());
}

TEST(CameraConvert, APixelsOwnFaultsAreLeftToThePixel) {
  msg::CameraDetections s = dds::to_msg(sample_frame(true), "robot1", dds::to_stamp(1.0), 1, "");
  s.pixels()[0].u(std::nan(""));
  s.pixels()[1].type(static_cast<msg::LandmarkType>(77));
  camera::CameraFrame out;
  ASSERT_FALSE(dds::from_msg(s, out).has_value());
  ASSERT_EQ(out.pixels.size(), 2u);
  EXPECT_TRUE(std::isnan(out.pixels[0].pixel.x()));  // the projection refuses it (outside_image)
  EXPECT_FALSE(is_valid(out.pixels[1].type));        // the filter drops it (unknown_type)
}

TEST(CameraConvert, ThePointCovarianceIsCarriedBothWays) {
  Observation o;
  o.p_body = {3.0, -1.0};
  o.covariance << 0.04, 0.015, 0.015, 0.01;
  const msg::LandmarkDetection d = dds::to_msg(o);
  EXPECT_EQ(d.covariance(), (std::array<double, 4>{0.04, 0.015, 0.015, 0.01}));
  msg::Landmarks frame;
  frame.items().push_back(d);
  frame.items().push_back(dds::to_msg(Observation{}));  // no covariance: all zero on the wire
  EXPECT_EQ(frame.items()[1].covariance(), (std::array<double, 4>{}));
  std::vector<Observation> back;
  ASSERT_TRUE(dds::from_msg(frame, back));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].covariance, o.covariance);
  EXPECT_FALSE(back[1].has_covariance());
}

}  // namespace
}  // namespace ilm
