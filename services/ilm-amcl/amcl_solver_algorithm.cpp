#include "amcl_solver_algorithm.hpp"

#include <cmath>

#include "ilm/dds/convert.hpp"

namespace ilm {

AmclSolverAlgorithm::AmclSolverAlgorithm(dds::Participant& participant, const FieldMap& map,
                                         const AmclConfig& amcl_config, std::string robot_id)
    : robot_id_(std::move(robot_id)),
      amcl_(map, amcl_config),
      odometry_reader_(
          participant, "odometry",
          [this](const msg::Odometry& s, const dds::fdds::SampleInfo&) { on_odometry(s); },
          dds::for_robot(robot_id_)) {}

void AmclSolverAlgorithm::on_odometry(const msg::Odometry& sample) {
  const double t = dds::to_seconds(sample.stamp());
  const Odometry u = dds::from_msg(sample);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!std::isfinite(t) || !u.is_finite() || std::abs(u.v_forward) > kMaxSpeed ||
      std::abs(u.v_side) > kMaxSpeed || std::abs(u.yaw_rate) > kMaxYawRate || t < last_odometry_time_) {
    ++dropped_odometry_;
    return;
  }
  last_odometry_time_ = t;
  odometry_.emplace_back(t, u);
  integrate_odometry_until(t - kMaxOdometryWait);
}

void AmclSolverAlgorithm::integrate_odometry_until(double t) {
  while (!odometry_.empty() && odometry_.front().first <= t) {
    amcl_.add_odometry(odometry_.front().first, odometry_.front().second);
    odometry_.pop_front();
  }
}

void AmclSolverAlgorithm::maybe_start_from(const dds::FusedPrior* prior) {
  if (not_ok_in_a_row_ < kRestartAfterFrames || !prior) return;
  amcl_.initialize_around(prior->pose);
  not_ok_in_a_row_ = 0;
}

SolverAnswer AmclSolverAlgorithm::solve(const SolverFrame& frame, const dds::FusedPrior* prior) {
  std::lock_guard<std::mutex> lock(mutex_);
  integrate_odometry_until(frame.t);
  maybe_start_from(prior);
  const AmclEstimate& e = amcl_.add_frame(frame.t, frame.observations);
  const double solve_us = frame.solve_time_us();
  const int seen = static_cast<int>(frame.observations.size());
  not_ok_in_a_row_ = e.status == AmclStatus::Ok && seen > 0 ? 0 : not_ok_in_a_row_ + 1;
  return {dds::to_estimate(e, seen, frame.robot_id, frame.sample.stamp(), frame.sample.frame_id(),
                           frame.solver_name, solve_us, kMinSigma, kMinHeadingSigma),
          e.status == AmclStatus::InvalidInput};
}

void AmclSolverAlgorithm::set_pose(const Pose2& T_world_body, double /*last_frame_stamp*/) {
  std::lock_guard<std::mutex> lock(mutex_);
  amcl_.initialize_around(T_world_body);
  not_ok_in_a_row_ = 0;  // a fused state restarts nothing until the cloud has had its chance
}

void AmclSolverAlgorithm::relocalize() {
  std::lock_guard<std::mutex> lock(mutex_);
  amcl_.initialize_uniform();  // the whole field: the robot may be anywhere
  not_ok_in_a_row_ = 0;
}

}  // namespace ilm
