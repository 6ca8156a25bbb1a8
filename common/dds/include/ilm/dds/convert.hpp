#pragma once
// Conversions between the IDL types (ilm_msgs.idl) and the core's. Values are copied as they are:
// checking them is the receiver's job (the core gives a defined status for every bad value).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/amcl/amcl.hpp"
#include "ilm/core/estimation/solve_result.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/landmark.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

/// The IDL's bound on the items of a `detections` or `landmarks` sample.
inline constexpr std::size_t kMaxLandmarkItems = 256;

double to_seconds(const msg::TimeStamp& stamp);
/// Seconds to a stamp; a negative or non-finite time gives zero.
msg::TimeStamp to_stamp(double seconds);
/// Nanoseconds to a stamp and back, exactly (a double of epoch seconds keeps only ~0.2 us): for
/// stamps that must compare equal after a round trip (ilm-sim's ticks, fusion's kept swap command).
/// A negative time gives zero.
msg::TimeStamp stamp_from_ns(std::int64_t ns);
std::int64_t ns_of(const msg::TimeStamp& stamp);
/// Seconds since the epoch, now (system clock: comparable across processes on one machine).
double now_seconds();

msg::Pose2D to_msg(const Pose2& pose);
Pose2 from_msg(const msg::Pose2D& pose);

/// A 3 x 3 pose covariance (x, y, theta) as the IDL's row-major double[9], and back: the one
/// conversion every topic with a covariance (pose_estimate, fused_state, team/pose) uses.
std::array<double, 9> covariance_to_msg(const Eigen::Matrix3d& covariance);
Eigen::Matrix3d covariance_from_msg(const std::array<double, 9>& row_major);

/// nullopt for an enumerator no other vendor's writer should send (the sample is then malformed).
std::optional<ilm::LandmarkType> from_msg(msg::LandmarkType type);
msg::LandmarkType to_msg(ilm::LandmarkType type);
msg::PoseStatus to_msg(SolveStatus status);

/// A point's 2 x 2 covariance as the IDL's row-major double[4] (LandmarkDetection.covariance), and
/// back. All zero means unknown, both ways (Observation::has_covariance).
std::array<double, 4> point_covariance_to_msg(const Eigen::Matrix2d& covariance);
Eigen::Matrix2d point_covariance_from_msg(const std::array<double, 4>& row_major);

/// The body-frame observations of a `landmarks` sample, with their covariances (zero where the
/// writer gave none); false when a detection has an unknown type.
bool from_msg(const msg::Landmarks& sample, std::vector<ilm::Observation>& out);
/// One item of a `detections` or `landmarks` sample as an Observation of `type` (the item's own,
/// converted by the caller), its covariance included. Values are copied unchecked.
ilm::Observation observation_of(const msg::LandmarkDetection& item, ilm::LandmarkType type);
/// One item of a `detections` or `landmarks` sample (the frame is the topic's), its covariance
/// included.
msg::LandmarkDetection to_msg(const ilm::Observation& observation);

/// A `pose_estimate` sample for a solve of the frame `frame_id` observed at `stamp`.
msg::PoseEstimate to_estimate(const SolveResult& result, const std::string& robot_id,
                              const msg::TimeStamp& stamp, unsigned long long frame_id,
                              const std::string& solver, double solve_time_us);

/// A `pose_estimate` sample for an aMCL update of the frame `frame_id` (`observations` landmarks):
/// the same topic and meaning as ILM's, so that no reader can tell the solvers apart. Statuses:
/// Ok -> POSE_OK, Ambiguous -> POSE_AMBIGUOUS, Uncertain -> POSE_NOT_LOCALIZED, InvalidInput ->
/// POSE_INVALID_INPUT, and a frame without landmarks POSE_TOO_FEW_LANDMARKS (the cloud only moved:
/// nothing new to fuse). The covariance is the cluster's, floored at `min_sigma` [m] and
/// `min_heading_sigma` [rad] per axis so that a collapsed cloud does not claim millimetres.
msg::PoseEstimate to_estimate(const AmclEstimate& estimate, int observations, const std::string& robot_id,
                              const msg::TimeStamp& stamp, unsigned long long frame_id,
                              const std::string& solver, double solve_time_us, double min_sigma,
                              double min_heading_sigma);

Odometry from_msg(const msg::Odometry& sample);
/// An `odometry` sample of `robot_id` measured at `stamp`.
msg::Odometry to_msg(const Odometry& odometry, const std::string& robot_id, const msg::TimeStamp& stamp);

}  // namespace ilm::dds
