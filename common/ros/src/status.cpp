#include "ilm/ros/status.hpp"

#include <cstdio>

#include "ilm/ros/pose.hpp"

namespace ilm::ros {
namespace {

KeyValue key_value(const std::string& key, const std::string& value) {
  KeyValue kv;
  kv.key(key);
  kv.value(value);
  return kv;
}

}  // namespace

DiagnosticArray to_diagnostics(const LocalizationStatus& status, const Time& stamp) {
  DiagnosticStatus entry;
  entry.level(status.localized ? diagnostic_msgs::msg::dds_::DiagnosticStatus_Constants::OK
                               : diagnostic_msgs::msg::dds_::DiagnosticStatus_Constants::WARN);
  entry.name("ilm/localization");
  entry.hardware_id(status.robot_id);
  entry.message(status.localized ? "localized" : "not localized");
  char quality[32];
  std::snprintf(quality, sizeof quality, "%.3f", status.quality);
  entry.values().push_back(key_value("localized", status.localized ? "true" : "false"));
  entry.values().push_back(key_value("active_solver", status.active_solver));
  entry.values().push_back(key_value("quality", quality));
  DiagnosticArray out;
  out.header().stamp(stamp);
  out.status().push_back(entry);
  return out;
}

TransformStamped map_to_odom(const Pose2& map_body, const Pose2& odom_body, const Time& stamp,
                             const std::string& map_frame, const std::string& odom_frame) {
  // T_odom_body^-1: rotate the negated translation back by -theta.
  const double c = std::cos(odom_body.theta), s = std::sin(odom_body.theta);
  const Pose2 body_odom{-(c * odom_body.x + s * odom_body.y), -(-s * odom_body.x + c * odom_body.y),
                        wrap_angle(-odom_body.theta)};
  const Pose2 map_odom = map_body.compose(body_odom);
  TransformStamped out;
  out.header().stamp(stamp);
  out.header().frame_id(map_frame);
  out.child_frame_id(odom_frame);
  out.transform().translation().x(map_odom.x);
  out.transform().translation().y(map_odom.y);
  out.transform().translation().z(0.0);
  out.transform().rotation(yaw_to_quaternion(map_odom.theta));
  return out;
}

}  // namespace ilm::ros
