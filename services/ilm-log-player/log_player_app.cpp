#include "log_player_app.hpp"

#include <algorithm>
#include <thread>

#include "ilm/dds/convert.hpp"

namespace ilm {

LogPlayerApp::LogPlayerApp(dds::Participant& participant, const std::string& process_name,
                           const std::string& robot_id)
    : robot_id_(robot_id),
      health_(participant, process_name, robot_id),
      detections_(participant, "detections"),
      odometry_(participant, "odometry") {}

void LogPlayerApp::publish_frame(double t, unsigned long long frame_id,
                                 const std::vector<Observation>& landmarks) {
  msg::Detections out;
  out.robot_id(robot_id_);
  out.stamp(dds::to_stamp(t));  // the log's time: the frame's exposure time
  out.frame_id(frame_id);
  const std::size_t kept = std::min(landmarks.size(), dds::kMaxLandmarkItems);
  items_cut_ += landmarks.size() - kept;
  out.items().reserve(kept);
  for (std::size_t i = 0; i < kept; ++i) out.items().push_back(dds::to_msg(landmarks[i]));
  const bool written = detections_.write(out);
  health_.count_write(written);
  if (written) ++frames_published_;
}

void LogPlayerApp::publish_odometry(double t, const Odometry& odometry) {
  const bool written = odometry_.write(dds::to_msg(odometry, robot_id_, dds::to_stamp(t)));
  health_.count_write(written);
  if (written) ++odometry_published_;
}

void LogPlayerApp::publish_health(msg::HealthState state, const std::string& note) {
  const std::string detail = note + "; frames=" + std::to_string(frames_published_) +
                             " odometry=" + std::to_string(odometry_published_) +
                             " items_beyond_bound=" + std::to_string(items_cut_);
  health_.publish(state, detail, items_cut_);
}

bool LogPlayerApp::wait_for_subscriber(std::chrono::milliseconds timeout,
                                       const std::atomic<bool>& stop) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (detections_.matched() == 0) {
    if (stop || std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace ilm
