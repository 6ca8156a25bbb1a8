// common/ros: the ROS 2 types on the wire (names, no key, CDR layout), the ros2msg schemas, and the
// conversions between ROS 2 messages and the core's types, malformed samples included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "ilm/ros/names.hpp"
#include "ilm/ros/odometry.hpp"
#include "ilm/ros/pose.hpp"
#include "ilm/ros/schemas.hpp"
#include "ilm/ros/stamp.hpp"
#include "ilm/ros/status.hpp"
#include "ilm/ros/vision.hpp"
#include "ilm_ros_msgs/ilm_ros_msgsPubSubTypes.h"

namespace {

using namespace ilm::ros;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double read_double(const eprosima::fastrtps::rtps::SerializedPayload_t& payload, std::size_t offset) {
  double value = 0.0;
  std::memcpy(&value, payload.data + offset, sizeof value);
  return value;
}

TEST(RosNames, TopicsAndTypesAsRmwNamesThem) {
  EXPECT_EQ(dds_topic(ros_topic("", "/ilm/pose")), "rt/ilm/pose");
  EXPECT_EQ(dds_topic(ros_topic("/robot1", "initialpose")), "rt/robot1/initialpose");
  EXPECT_EQ(dds_type("geometry_msgs/msg/PoseWithCovarianceStamped"),
            "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_");
  EXPECT_EQ(dds_type("geometry_msgs/PoseWithCovarianceStamped"), "");
  EXPECT_EQ(normalize_namespace(""), std::string());
  EXPECT_EQ(normalize_namespace("robot1"), std::string("/robot1"));
  EXPECT_EQ(normalize_namespace("/team_a/robot1"), std::string("/team_a/robot1"));
  EXPECT_FALSE(normalize_namespace("/1robot"));
  EXPECT_FALSE(normalize_namespace("a//b"));
  EXPECT_FALSE(normalize_namespace("a-b"));
  EXPECT_FALSE(normalize_namespace("a/"));
}

TEST(RosTypes, RegisteredUnderTheirRosDdsNamesWithoutKey) {
  geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType pose_type;
  EXPECT_STREQ(pose_type.getName(), "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_");
  EXPECT_FALSE(pose_type.m_isGetKeyDefined);
  soccer_vision_3d_msgs::msg::dds_::MarkingArray_PubSubType markings_type;
  EXPECT_STREQ(markings_type.getName(), "soccer_vision_3d_msgs::msg::dds_::MarkingArray_");
  EXPECT_FALSE(markings_type.m_isGetKeyDefined);
}

// The bytes a ROS 2 node expects: plain CDR, little endian, members in the .msg's order.
TEST(RosTypes, PoseWithCovarianceStampedCdrLayout) {
  Eigen::Matrix3d covariance;
  covariance << 0.04, 0.01, 0.002, 0.01, 0.09, 0.003, 0.002, 0.003, 0.0025;
  PoseWithCovarianceStamped sample =
      to_pose_with_covariance(ilm::Pose2{1.5, -2.0, 0.5}, covariance, make_time(100, 250), "map");
  geometry_msgs::msg::dds_::PoseWithCovarianceStamped_PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  ASSERT_TRUE(type.serialize(&sample, &payload));
  // 4 encapsulation bytes, then: sec, nanosec, string length 4, "map\0", 7 doubles, 36 doubles.
  ASSERT_EQ(payload.length, 4u + 16u + 7u * 8u + 36u * 8u);
  EXPECT_EQ(payload.data[0], 0x00);
  EXPECT_EQ(payload.data[1], 0x01);  // CDR_LE
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0, length = 0;
  std::memcpy(&sec, payload.data + 4, 4);
  std::memcpy(&nanosec, payload.data + 8, 4);
  std::memcpy(&length, payload.data + 12, 4);
  EXPECT_EQ(sec, 100);
  EXPECT_EQ(nanosec, 250u);
  EXPECT_EQ(length, 4u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(payload.data + 16)), "map");
  EXPECT_EQ(read_double(payload, 20), 1.5);                         // position.x
  EXPECT_EQ(read_double(payload, 28), -2.0);                        // position.y
  EXPECT_DOUBLE_EQ(read_double(payload, 44 + 16), std::sin(0.25));  // orientation.z
  EXPECT_DOUBLE_EQ(read_double(payload, 44 + 24), std::cos(0.25));  // orientation.w
  const std::size_t cov = 76;
  EXPECT_EQ(read_double(payload, cov + 0 * 8), 0.04);               // xx
  EXPECT_EQ(read_double(payload, cov + 1 * 8), 0.01);               // xy
  EXPECT_EQ(read_double(payload, cov + 5 * 8), 0.002);              // x-yaw
  EXPECT_EQ(read_double(payload, cov + 7 * 8), 0.09);               // yy
  EXPECT_EQ(read_double(payload, cov + 31 * 8), 0.003);             // yaw-y
  EXPECT_EQ(read_double(payload, cov + 35 * 8), 0.0025);            // yaw-yaw
  EXPECT_EQ(read_double(payload, cov + 14 * 8), kUnknownVariance);  // zz
}

// Two packages' Goalpost types meet in GoalpostArray's text (soccer_vision_3d_msgs and
// soccer_vision_attribute_msgs): every reference names its package, or Foxglove's parser refuses
// the text ("Cannot unambiguously determine fully-qualified type name for 'Goalpost'").
TEST(RosSchemas, GoalpostArrayNamesEveryTypeWithItsPackage) {
  const std::string schema(ros2msg_schema("soccer_vision_3d_msgs/msg/GoalpostArray"));
  ASSERT_FALSE(schema.empty());
  EXPECT_NE(schema.find("soccer_vision_3d_msgs/Goalpost[] posts"), std::string::npos) << schema;
  EXPECT_EQ(schema.find("\nGoalpost[]"), std::string::npos) << schema;
  EXPECT_EQ(schema.find("\nGoalpost "), std::string::npos) << schema;
}

TEST(RosSchemas, PoseWithCovarianceStampedCarriesItsDependencies) {
  const std::string_view schema = ros2msg_schema("geometry_msgs/msg/PoseWithCovarianceStamped");
  ASSERT_FALSE(schema.empty());
  // Its own package's types named with the package, so that no reader has to resolve a bare name.
  const std::string_view own = "std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n";
  EXPECT_EQ(schema.substr(0, own.size()), own);
  const std::string separator = std::string(80, '=') + "\n";
  for (const char* dep : {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
                          "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion"}) {
    const std::string header = separator + "MSG: " + dep + "\n";
    EXPECT_NE(schema.find(header), std::string_view::npos) << dep;
    EXPECT_EQ(schema.find(header), schema.rfind(header)) << dep << " listed twice";
  }
  EXPECT_NE(schema.find("float64[36] covariance\n"), std::string_view::npos);
  EXPECT_TRUE(ros2msg_schema("geometry_msgs/msg/Nothing").empty());
  for (const char* type :
       {"soccer_vision_3d_msgs/msg/MarkingArray", "soccer_vision_3d_msgs/msg/GoalpostArray",
        "nav_msgs/msg/Odometry", "tf2_msgs/msg/TFMessage", "diagnostic_msgs/msg/DiagnosticArray"})
    EXPECT_FALSE(ros2msg_schema(type).empty()) << type;
}

TEST(RosPose, CovarianceInRosRowMajorOrderAndBack) {
  Eigen::Matrix3d covariance;
  covariance << 1, 2, 3, 2, 5, 6, 3, 6, 9;
  const auto ros = planar_to_ros_covariance(covariance);
  EXPECT_EQ(ros[0], 1);
  EXPECT_EQ(ros[1], 2);
  EXPECT_EQ(ros[6], 2);
  EXPECT_EQ(ros[7], 5);
  EXPECT_EQ(ros[5], 3);
  EXPECT_EQ(ros[30], 3);
  EXPECT_EQ(ros[11], 6);
  EXPECT_EQ(ros[31], 6);
  EXPECT_EQ(ros[35], 9);
  EXPECT_EQ(ros[14], kUnknownVariance);
  EXPECT_EQ(ros[21], kUnknownVariance);
  EXPECT_EQ(ros[28], kUnknownVariance);
  EXPECT_EQ(ros[2], 0.0);
  EXPECT_TRUE(ros_to_planar_covariance(ros).isApprox(covariance));
}

TEST(RosPose, YawRoundTripsThroughTheQuaternion) {
  for (const double yaw : {0.0, 0.3, -1.2, 3.1, -3.1})
    EXPECT_NEAR(quaternion_to_yaw(yaw_to_quaternion(yaw)), yaw, 1e-12);
  Quaternion scaled = yaw_to_quaternion(0.7);
  scaled.z(scaled.z() * 3);
  scaled.w(scaled.w() * 3);
  EXPECT_NEAR(quaternion_to_yaw(scaled), 0.7, 1e-12);
}

PoseWithCovarianceStamped initial_pose(double x, double y, double yaw, const std::string& frame = "map") {
  return to_pose_with_covariance(ilm::Pose2{x, y, yaw}, Eigen::Matrix3d::Identity() * 0.25, make_time(5, 0),
                                 frame);
}

TEST(RosPose, InitialPoseBecomesTheSetPose) {
  const auto pose = set_pose_from_ros(initial_pose(-3.0, 1.0, 2.0), SetPoseLimits{});
  ASSERT_TRUE(pose);
  EXPECT_DOUBLE_EQ(pose->x, -3.0);
  EXPECT_DOUBLE_EQ(pose->y, 1.0);
  EXPECT_NEAR(pose->theta, 2.0, 1e-12);
  EXPECT_TRUE(set_pose_from_ros(initial_pose(0, 0, 0, ""), SetPoseLimits{}));
}

TEST(RosPose, MalformedInitialPoseIsRefusedWithItsReason) {
  DropReason reason{};
  EXPECT_FALSE(set_pose_from_ros(initial_pose(kNaN, 0, 0), SetPoseLimits{}, &reason));
  EXPECT_EQ(reason, DropReason::NonFinite);
  EXPECT_FALSE(set_pose_from_ros(initial_pose(1e9, 0, 0), SetPoseLimits{}, &reason));
  EXPECT_EQ(reason, DropReason::OutOfRange);
  EXPECT_FALSE(set_pose_from_ros(initial_pose(0, 0, 0, "odom"), SetPoseLimits{}, &reason));
  EXPECT_EQ(reason, DropReason::WrongFrame);
  PoseWithCovarianceStamped zero = initial_pose(0, 0, 0);
  zero.pose().pose().orientation().w(0.0);
  EXPECT_FALSE(set_pose_from_ros(zero, SetPoseLimits{}, &reason));
  EXPECT_EQ(reason, DropReason::BadQuaternion);
}

MarkingIntersection intersection(double x, double y, int rays, float confidence) {
  MarkingIntersection item;
  item.center().x(x);
  item.center().y(y);
  item.num_rays(rays);
  item.rays().resize(static_cast<std::size_t>(std::max(rays, 0)));
  item.confidence().confidence(confidence);
  return item;
}

MarkingArray markings(std::initializer_list<MarkingIntersection> items,
                      const std::string& frame = "base_footprint") {
  MarkingArray sample;
  sample.header().frame_id(frame);
  sample.header().stamp(make_time(10, 0));
  sample.intersections() = items;
  return sample;
}

TEST(RosVision, IntersectionsByRaysBecomeLTXLandmarks) {
  const VisionConversion out =
      from_ros(markings({intersection(1.0, 0.5, 2, 0.9f), intersection(2.0, -1.0, 3, -1.0f),
                         intersection(3.0, 0.0, 4, 1.0f)}),
               VisionLimits{});
  ASSERT_EQ(out.observations.size(), 3u);
  EXPECT_EQ(out.observations[0].type, ilm::LandmarkType::L);
  EXPECT_EQ(out.observations[1].type, ilm::LandmarkType::T);
  EXPECT_EQ(out.observations[2].type, ilm::LandmarkType::X);
  EXPECT_EQ(out.observations[0].p_body, Eigen::Vector2d(1.0, 0.5));
  EXPECT_FLOAT_EQ(static_cast<float>(out.observations[0].confidence), 0.9f);
  EXPECT_EQ(out.observations[1].confidence, VisionLimits{}.unknown_confidence);
  EXPECT_FALSE(out.observations[0].has_covariance());
  EXPECT_EQ(out.dropped.total(), 0u);
}

TEST(RosVision, MalformedItemsAreDroppedAndCountedByReason) {
  const VisionConversion out =
      from_ros(markings({intersection(1.0, 0.0, 5, 0.9f), intersection(1.0, 0.0, -3, 0.9f),
                         intersection(kNaN, 0.0, 2, 0.9f), intersection(1e6, 0.0, 2, 0.9f),
                         intersection(1.0, 0.0, 2, 1.5f), intersection(1.0, 0.0, 2, 0.0f),
                         intersection(1.0, 0.0, 2, std::nanf("")), intersection(1.0, 1.0, 3, 0.8f)}),
               VisionLimits{});
  ASSERT_EQ(out.observations.size(), 1u);
  EXPECT_EQ(out.dropped.count(DropReason::UnknownRays), 2u);
  EXPECT_EQ(out.dropped.count(DropReason::NonFinite), 2u);
  EXPECT_EQ(out.dropped.count(DropReason::OutOfRange), 1u);
  EXPECT_EQ(out.dropped.count(DropReason::BadConfidence), 2u);
  EXPECT_EQ(out.dropped.to_string(), "non_finite=2 out_of_range=1 unknown_rays=2 bad_confidence=2");
}

TEST(RosVision, SampleInAnotherFrameOrWithABadStampIsDroppedWhole) {
  const VisionConversion wrong = from_ros(
      markings({intersection(1, 0, 2, 0.9f), intersection(2, 0, 3, 0.9f)}, "camera_optical"), VisionLimits{});
  EXPECT_TRUE(wrong.observations.empty());
  EXPECT_EQ(wrong.dropped.count(DropReason::WrongFrame), 2u);
  MarkingArray bad_stamp = markings({intersection(1, 0, 2, 0.9f)});
  bad_stamp.header().stamp().nanosec(2000000000u);
  EXPECT_EQ(from_ros(bad_stamp, VisionLimits{}).dropped.count(DropReason::OutOfRange), 1u);
}

TEST(RosVision, MoreItemsThanOneDetectionsSampleHoldsAreCounted) {
  MarkingArray sample = markings({});
  sample.intersections().assign(300, intersection(1.0, 0.0, 2, 0.9f));
  const VisionConversion out = from_ros(sample, VisionLimits{});
  EXPECT_EQ(out.observations.size(), 256u);
  EXPECT_EQ(out.dropped.count(DropReason::TooMany), 44u);
}

TEST(RosVision, GoalpostGroundPointIsTheBoxCentre) {
  GoalpostArray sample;
  sample.header().frame_id("base_footprint");
  Goalpost post;
  post.bb().center().position().x(4.0);
  post.bb().center().position().y(-0.8);
  post.bb().center().position().z(0.6);
  post.bb().size().z(1.2);
  post.confidence().confidence(-1.0f);
  sample.posts().push_back(post);
  post.confidence().confidence(-0.5f);
  sample.posts().push_back(post);
  const VisionConversion out = from_ros(sample, VisionLimits{});
  ASSERT_EQ(out.observations.size(), 1u);
  EXPECT_EQ(out.observations[0].type, ilm::LandmarkType::GoalPost);
  EXPECT_EQ(out.observations[0].p_body, Eigen::Vector2d(4.0, -0.8));
  EXPECT_EQ(out.observations[0].confidence, 0.5);
  EXPECT_EQ(out.dropped.count(DropReason::BadConfidence), 1u);
}

TEST(RosOdometry, BodyTwistBecomesOurOdometry) {
  OdometryMsg sample;
  sample.child_frame_id("base_footprint");
  sample.twist().twist().linear().x(0.3);
  sample.twist().twist().linear().y(-0.1);
  sample.twist().twist().angular().z(0.4);
  const auto odometry = from_ros(sample, OdometryLimits{});
  ASSERT_TRUE(odometry);
  EXPECT_EQ(odometry->v_forward, 0.3);
  EXPECT_EQ(odometry->v_side, -0.1);
  EXPECT_EQ(odometry->yaw_rate, 0.4);
  DropReason reason{};
  sample.twist().twist().linear().x(kNaN);
  EXPECT_FALSE(from_ros(sample, OdometryLimits{}, &reason));
  EXPECT_EQ(reason, DropReason::NonFinite);
  sample.twist().twist().linear().x(50.0);
  EXPECT_FALSE(from_ros(sample, OdometryLimits{}, &reason));
  EXPECT_EQ(reason, DropReason::OutOfRange);
}

TEST(RosStatus, DiagnosticsSayLocalizedSolverAndQuality) {
  const DiagnosticArray array = to_diagnostics({"robot1", true, "ilm", 0.8125}, make_time(3, 0));
  ASSERT_EQ(array.status().size(), 1u);
  const DiagnosticStatus& status = array.status()[0];
  EXPECT_EQ(status.level(), 0);
  EXPECT_EQ(status.hardware_id(), "robot1");
  ASSERT_EQ(status.values().size(), 3u);
  EXPECT_EQ(status.values()[0].value(), "true");
  EXPECT_EQ(status.values()[1].value(), "ilm");
  EXPECT_EQ(status.values()[2].value(), "0.812");
  EXPECT_EQ(to_diagnostics({"robot1", false, "", 0.0}, make_time(3, 0)).status()[0].level(), 1);
}

TEST(RosStatus, MapToOdomComposesBackToTheMapPose) {
  const ilm::Pose2 map_body{1.0, 2.0, 0.5}, odom_body{-0.5, 0.3, -1.0};
  const TransformStamped tf = map_to_odom(map_body, odom_body, make_time(1, 0), "map", "odom");
  EXPECT_EQ(tf.header().frame_id(), "map");
  EXPECT_EQ(tf.child_frame_id(), "odom");
  const ilm::Pose2 map_odom{tf.transform().translation().x(), tf.transform().translation().y(),
                            quaternion_to_yaw(tf.transform().rotation())};
  const ilm::Pose2 back = map_odom.compose(odom_body);
  EXPECT_NEAR(back.x, map_body.x, 1e-12);
  EXPECT_NEAR(back.y, map_body.y, 1e-12);
  EXPECT_NEAR(back.theta, map_body.theta, 1e-12);
}

}  // namespace
