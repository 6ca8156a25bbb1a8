#include "ros_bridge.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "ilm/core/team/teammate_table.hpp"
#include "ilm/dds/control.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/ros/names.hpp"
#include "ilm/ros/stamp.hpp"
#include "ilm/ros/status.hpp"

namespace ilm {
namespace {

// The DDS topic of the ROS topic `name` under the namespace.
std::string topic(const RosBridgeConfig& config, const char* name) {
  return ros::dds_topic(ros::ros_topic(config.ros_namespace, name));
}

// The QoS profile of a ROS topic (config/dds/topics.xml): named like the ROS topic without its
// namespace, so one file serves every robot.
std::string profile(const char* name) {
  return std::string("ros/") + name;
}

dds::ReaderOptions ros_reader(const char* name) {
  dds::ReaderOptions options;
  options.profile = profile(name);
  return options;
}

ros::Time to_ros(const msg::TimeStamp& stamp) {
  return ros::make_time(stamp.sec(), stamp.nanosec());
}

msg::TimeStamp from_ros(const ros::Time& stamp) {
  msg::TimeStamp out;
  out.sec(stamp.sec());
  out.nanosec(stamp.nanosec());
  return out;
}

/// A warning for the first drop of a reason and then every 100th: a misconfigured ROS side is seen
/// in the log without flooding it.
bool worth_a_warning(std::uint64_t count) {
  return count == 1 || count % 100 == 0;
}

Pose2 pose_of(const msg::FusedState& state) {
  return dds::from_msg(state.pose());
}

}  // namespace

RosBridge::RosBridge(dds::Participant& participant, const RosBridgeConfig& config)
    : config_(config),
      health_(participant, config.process_name, config.robot_id),
      pose_(participant, topic(config_, "ilm/pose"), profile("ilm/pose")),
      status_(participant, topic(config_, "ilm/status"), profile("ilm/status")),
      control_(participant, "control"),
      detections_(participant, "detections"),
      odometry_(participant, "odometry"),
      fused_(
          participant, "fused_state",
          [this](const msg::FusedState& s, const dds::fdds::SampleInfo&) { on_fused_state(s); },
          dds::for_robot(config_.robot_id)),
      initial_pose_reader_(
          participant, topic(config_, "initialpose"),
          [this](const ros::PoseWithCovarianceStamped& s, const dds::fdds::SampleInfo&) {
            on_initial_pose(s);
          },
          ros_reader("initialpose")),
      markings_(
          participant, topic(config_, "vision/markings"),
          [this](const ros::MarkingArray& s, const dds::fdds::SampleInfo&) { on_markings(s); },
          ros_reader("vision/markings")),
      goalposts_(
          participant, topic(config_, "vision/goalposts"),
          [this](const ros::GoalpostArray& s, const dds::fdds::SampleInfo&) { on_goalposts(s); },
          ros_reader("vision/goalposts")),
      odometry_reader_(
          participant, topic(config_, "odom"),
          [this](const ros::OdometryMsg& s, const dds::fdds::SampleInfo&) { on_odometry(s); },
          ros_reader("odom")) {
  if (!config_.odom_frame.empty()) tf_.emplace(participant, topic(config_, "tf"), profile("tf"));
  spdlog::info("bridging robot '{}' to ROS 2 on domain {}: namespace '{}', /ilm/pose in '{}', {}",
               config_.robot_id, participant.domain_id(), config_.ros_namespace, config_.map_frame,
               config_.odom_frame.empty() ? std::string("no /tf") : "/tf map -> " + config_.odom_frame);
}

void RosBridge::count_drop_locked(ros::DropReason reason) {
  drops_.add(reason);
  if (worth_a_warning(drops_.count(reason)))
    spdlog::warn("ROS sample dropped ({} #{})", ros::to_string(reason), drops_.count(reason));
}

void RosBridge::on_fused_state(const msg::FusedState& state) {
  health_.count_received();
  std::lock_guard<std::mutex> lock(mutex_);
  // Fusion checks its own output, but a sample on the wire may come from anyone's writer: nothing
  // non-finite reaches a ROS consumer.
  const auto& c = state.covariance();
  if (!pose_of(state).is_finite() ||
      !std::all_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); })) {
    count_drop_locked(ros::DropReason::NonFinite);
    return;
  }
  if (!ros::is_valid(to_ros(state.stamp()))) {
    count_drop_locked(ros::DropReason::OutOfRange);
    return;
  }
  last_fused_ = state;
  // Before fusion's first accepted estimate its pose is no localization: a ROS consumer (Nav2, a
  // planner) would take it for one. /ilm/status says "not localized" meanwhile.
  if (!state.localized()) return;
  const Pose2 pose = pose_of(state);
  const ros::Time stamp = to_ros(state.stamp());
  const bool written = pose_.write(ros::to_pose_with_covariance(
      pose, dds::covariance_from_msg(state.covariance()), stamp, config_.map_frame));
  health_.count_write(written);
  if (written) ++poses_out_;
  if (tf_ && odom_pose_) {
    ros::TFMessage tf;
    tf.transforms().push_back(
        ros::map_to_odom(pose, *odom_pose_, stamp, config_.map_frame, config_.odom_frame));
    const bool tf_written = tf_->write(tf);
    health_.count_write(tf_written);
    if (tf_written) ++tf_out_;
  }
}

bool RosBridge::tick() {
  std::lock_guard<std::mutex> lock(mutex_);
  ros::LocalizationStatus status;
  status.robot_id = config_.robot_id;
  ros::Time stamp = ros::make_time(0, 0);
  if (last_fused_) {
    status.localized = last_fused_->localized();
    status.active_solver = last_fused_->last_solver().to_string();
    status.quality = team_pose_quality(dds::covariance_from_msg(last_fused_->covariance()), status.localized);
    stamp = to_ros(last_fused_->stamp());
  } else {
    stamp = to_ros(dds::to_stamp(dds::now_seconds()));
  }
  const bool written = status_.write(ros::to_diagnostics(status, stamp));
  health_.count_write(written);
  if (written) ++status_out_;
  return true;
}

void RosBridge::on_initial_pose(const ros::PoseWithCovarianceStamped& sample) {
  health_.count_received();
  std::lock_guard<std::mutex> lock(mutex_);
  ++initial_pose_in_.samples;
  ros::SetPoseLimits limits;
  limits.map_frame = config_.map_frame;
  limits.max_abs_coordinate = config_.vision.max_abs_coordinate;
  ros::DropReason reason{};
  const std::optional<Pose2> pose = ros::set_pose_from_ros(sample, limits, &reason);
  if (!pose) {
    count_drop_locked(reason);
    return;
  }
  // Stamped now, as ilm-ctl's: the solvers and fusion ignore a set pose older than kMaxControlAge,
  // and rviz's stamp may come from another clock (sim time).
  const bool written = control_.write(dds::make_control(config_.robot_id, msg::CONTROL_SET_POSE, *pose));
  health_.count_write(written);
  if (written) ++initial_pose_in_.forwarded;
  spdlog::info("set pose from ROS: x {:.3f} y {:.3f} theta {:.3f}", pose->x, pose->y, pose->theta);
}

void RosBridge::publish_detections_locked(const ros::Time& stamp, const ros::VisionConversion& conversion) {
  for (std::size_t i = 0; i < ros::kDropReasonCount; ++i)
    for (std::uint64_t n = 0; n < conversion.dropped.by_reason[i]; ++n)
      count_drop_locked(static_cast<ros::DropReason>(i));
  vision_ignored_ += conversion.ignored;
  // A frame that gave no landmark of ours (nothing seen, or only ellipses, segments or dropped
  // items) is not sent: an empty frame tells the solver nothing.
  if (conversion.observations.empty()) return;
  msg::Detections out;
  out.robot_id(config_.robot_id);
  out.stamp(from_ros(stamp));
  out.frame_id(next_frame_id_++);
  out.items().reserve(conversion.observations.size());
  for (const Observation& observation : conversion.observations)
    out.items().push_back(dds::to_msg(observation));
  health_.count_write(detections_.write(out));
}

void RosBridge::on_markings(const ros::MarkingArray& sample) {
  health_.count_received();
  const ros::VisionConversion conversion = ros::from_ros(sample, config_.vision);
  std::lock_guard<std::mutex> lock(mutex_);
  ++markings_in_.samples;
  if (!conversion.observations.empty()) ++markings_in_.forwarded;
  publish_detections_locked(sample.header().stamp(), conversion);
}

void RosBridge::on_goalposts(const ros::GoalpostArray& sample) {
  health_.count_received();
  const ros::VisionConversion conversion = ros::from_ros(sample, config_.vision);
  std::lock_guard<std::mutex> lock(mutex_);
  ++goalposts_in_.samples;
  if (!conversion.observations.empty()) ++goalposts_in_.forwarded;
  publish_detections_locked(sample.header().stamp(), conversion);
}

void RosBridge::on_odometry(const ros::OdometryMsg& sample) {
  health_.count_received();
  ros::DropReason reason{};
  const std::optional<Odometry> odometry = ros::from_ros(sample, config_.odometry, &reason);
  std::lock_guard<std::mutex> lock(mutex_);
  ++odometry_in_.samples;
  if (!odometry) {
    count_drop_locked(reason);
    return;
  }
  const bool written =
      odometry_.write(dds::to_msg(*odometry, config_.robot_id, from_ros(sample.header().stamp())));
  health_.count_write(written);
  if (written) ++odometry_in_.forwarded;
  // The pose for map -> odom: only in the configured odometry frame, and only a finite one.
  const auto& p = sample.pose().pose();
  const Pose2 odom_pose{p.position().x(), p.position().y(), ros::quaternion_to_yaw(p.orientation())};
  if (!config_.odom_frame.empty() && sample.header().frame_id() == config_.odom_frame &&
      odom_pose.is_finite())
    odom_pose_ = odom_pose;
}

std::string RosBridge::detail() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto in = [](const char* name, const RosInputCounts& c) {
    return std::string(name) + "=" + std::to_string(c.forwarded) + "/" + std::to_string(c.samples);
  };
  std::string out = "pose=" + std::to_string(poses_out_) + " status=" + std::to_string(status_out_) +
                    " tf=" + std::to_string(tf_out_) + " " + in("markings", markings_in_) + " " +
                    in("goalposts", goalposts_in_) + " " + in("odom", odometry_in_) + " " +
                    in("initialpose", initial_pose_in_) + " ignored=" + std::to_string(vision_ignored_);
  const std::string drops = drops_.to_string();
  if (!drops.empty()) out += " drops: " + drops;
  return out;
}

void RosBridge::publish_health() {
  std::uint64_t drops = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    drops = drops_.total();
  }
  health_.publish(msg::HEALTH_OK, detail(), drops);
}

void RosBridge::stop() {
  std::uint64_t drops = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    drops = drops_.total();
  }
  health_.publish(msg::HEALTH_STOPPING, detail(), drops);
  health_.flush(std::chrono::milliseconds(500));
  spdlog::info("stopping: {}", detail());
}

}  // namespace ilm
