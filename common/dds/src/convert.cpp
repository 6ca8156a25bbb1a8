#include "ilm/dds/convert.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ilm::dds {

double to_seconds(const msg::TimeStamp& stamp) {
  return stamp.sec() + 1e-9 * stamp.nanosec();
}

msg::TimeStamp to_stamp(double seconds) {
  msg::TimeStamp stamp;
  if (!std::isfinite(seconds) || seconds < 0.0) return stamp;
  const double whole = std::floor(seconds);
  stamp.sec(static_cast<int32_t>(whole));
  stamp.nanosec(static_cast<uint32_t>(std::min(999999999.0, std::round((seconds - whole) * 1e9))));
  return stamp;
}

std::array<double, 9> covariance_to_msg(const Eigen::Matrix3d& covariance) {
  std::array<double, 9> row_major{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) row_major[static_cast<std::size_t>(3 * r + c)] = covariance(r, c);
  return row_major;
}

Eigen::Matrix3d covariance_from_msg(const std::array<double, 9>& row_major) {
  Eigen::Matrix3d covariance;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) covariance(r, c) = row_major[static_cast<std::size_t>(3 * r + c)];
  return covariance;
}

msg::TimeStamp stamp_from_ns(std::int64_t ns) {
  constexpr std::int64_t kNsPerSecond = 1000000000;
  msg::TimeStamp stamp;
  if (ns < 0) return stamp;
  stamp.sec(static_cast<std::int32_t>(ns / kNsPerSecond));
  stamp.nanosec(static_cast<std::uint32_t>(ns % kNsPerSecond));
  return stamp;
}

std::int64_t ns_of(const msg::TimeStamp& stamp) {
  return static_cast<std::int64_t>(stamp.sec()) * 1000000000 + stamp.nanosec();
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

msg::Pose2D to_msg(const Pose2& pose) {
  msg::Pose2D out;
  out.x(pose.x);
  out.y(pose.y);
  out.theta(pose.theta);
  return out;
}

Pose2 from_msg(const msg::Pose2D& pose) {
  return {pose.x(), pose.y(), pose.theta()};
}

std::optional<ilm::LandmarkType> from_msg(msg::LandmarkType type) {
  switch (type) {
    case msg::LANDMARK_L:
      return ilm::LandmarkType::L;
    case msg::LANDMARK_T:
      return ilm::LandmarkType::T;
    case msg::LANDMARK_X:
      return ilm::LandmarkType::X;
    case msg::LANDMARK_GOALPOST:
      return ilm::LandmarkType::GoalPost;
  }
  return std::nullopt;
}

msg::LandmarkType to_msg(ilm::LandmarkType type) {
  switch (type) {
    case ilm::LandmarkType::L:
      return msg::LANDMARK_L;
    case ilm::LandmarkType::T:
      return msg::LANDMARK_T;
    case ilm::LandmarkType::X:
      return msg::LANDMARK_X;
    case ilm::LandmarkType::GoalPost:
      return msg::LANDMARK_GOALPOST;
  }
  return msg::LANDMARK_L;
}

msg::PoseStatus to_msg(SolveStatus status) {
  switch (status) {
    case SolveStatus::Ok:
      return msg::POSE_OK;
    case SolveStatus::TooFewLandmarks:
      return msg::POSE_TOO_FEW_LANDMARKS;
    case SolveStatus::InvalidInput:
      return msg::POSE_INVALID_INPUT;
    case SolveStatus::TooManyLandmarks:
      return msg::POSE_TOO_MANY_LANDMARKS;
    case SolveStatus::DegenerateGeometry:
      return msg::POSE_DEGENERATE_GEOMETRY;
    case SolveStatus::HighError:
      return msg::POSE_HIGH_ERROR;
    case SolveStatus::Ambiguous:
      return msg::POSE_AMBIGUOUS;
    case SolveStatus::NotLocalized:
      return msg::POSE_NOT_LOCALIZED;
  }
  return msg::POSE_INVALID_INPUT;
}

std::array<double, 4> point_covariance_to_msg(const Eigen::Matrix2d& covariance) {
  return {covariance(0, 0), covariance(0, 1), covariance(1, 0), covariance(1, 1)};
}

Eigen::Matrix2d point_covariance_from_msg(const std::array<double, 4>& row_major) {
  Eigen::Matrix2d covariance;
  covariance << row_major[0], row_major[1], row_major[2], row_major[3];
  return covariance;
}

bool from_msg(const msg::Landmarks& sample, std::vector<ilm::Observation>& out) {
  out.clear();
  for (const msg::LandmarkDetection& d : sample.items()) {
    const auto type = from_msg(d.type());
    if (!type) return false;
    out.push_back(observation_of(d, *type));
  }
  return true;
}

ilm::Observation observation_of(const msg::LandmarkDetection& item, ilm::LandmarkType type) {
  ilm::Observation o;
  o.type = type;
  o.p_body = {item.x(), item.y()};
  o.confidence = item.confidence();
  o.covariance = point_covariance_from_msg(item.covariance());
  return o;
}

msg::LandmarkDetection to_msg(const ilm::Observation& observation) {
  msg::LandmarkDetection d;
  d.type(to_msg(observation.type));
  d.x(observation.p_body.x());
  d.y(observation.p_body.y());
  d.confidence(observation.confidence);
  d.covariance(point_covariance_to_msg(observation.covariance));
  return d;
}

msg::PoseEstimate to_estimate(const SolveResult& result, const std::string& robot_id,
                              const msg::TimeStamp& stamp, unsigned long long frame_id,
                              const std::string& solver, double solve_time_us) {
  msg::PoseEstimate e;
  e.robot_id(robot_id);
  e.stamp(stamp);
  e.frame_id(frame_id);
  e.solver(solver);
  e.status(to_msg(result.status));
  e.pose(to_msg(result.pose));
  e.covariance(covariance_to_msg(result.covariance));
  e.mean_error(result.mean_error);
  e.inliers(static_cast<uint32_t>(result.inliers));
  e.iterations(static_cast<uint32_t>(result.iterations));
  e.solve_time_us(solve_time_us);
  return e;
}

msg::PoseEstimate to_estimate(const AmclEstimate& estimate, int observations, const std::string& robot_id,
                              const msg::TimeStamp& stamp, unsigned long long frame_id,
                              const std::string& solver, double solve_time_us, double min_sigma,
                              double min_heading_sigma) {
  msg::PoseEstimate e;
  e.robot_id(robot_id);
  e.stamp(stamp);
  e.frame_id(frame_id);
  e.solver(solver);
  switch (estimate.status) {
    case AmclStatus::Ok:
      e.status(observations > 0 ? msg::POSE_OK : msg::POSE_TOO_FEW_LANDMARKS);
      break;
    case AmclStatus::Ambiguous:
      e.status(msg::POSE_AMBIGUOUS);
      break;
    case AmclStatus::Uncertain:
      e.status(msg::POSE_NOT_LOCALIZED);
      break;
    case AmclStatus::InvalidInput:
      e.status(msg::POSE_INVALID_INPUT);
      break;
  }
  if (observations == 0 && estimate.status != AmclStatus::InvalidInput) e.status(msg::POSE_TOO_FEW_LANDMARKS);
  e.pose(to_msg(estimate.pose));
  Eigen::Matrix3d c = estimate.covariance;
  // Adding to the diagonal keeps the matrix positive definite.
  const double floors[3] = {min_sigma * min_sigma, min_sigma * min_sigma,
                            min_heading_sigma * min_heading_sigma};
  for (int k = 0; k < 3; ++k) c(k, k) += std::max(0.0, floors[k] - c(k, k));
  e.covariance(covariance_to_msg(c));
  e.mean_error(0.0);  // no matching error: a particle filter weighs, it does not fit
  e.inliers(static_cast<uint32_t>(estimate.observations_used));
  e.iterations(1);
  e.solve_time_us(solve_time_us);
  return e;
}

Odometry from_msg(const msg::Odometry& sample) {
  return {sample.v_forward(), sample.v_side(), sample.yaw_rate()};
}

msg::Odometry to_msg(const Odometry& odometry, const std::string& robot_id, const msg::TimeStamp& stamp) {
  msg::Odometry out;
  out.robot_id(robot_id);
  out.stamp(stamp);
  out.v_forward(odometry.v_forward);
  out.v_side(odometry.v_side);
  out.yaw_rate(odometry.yaw_rate);
  return out;
}

}  // namespace ilm::dds
