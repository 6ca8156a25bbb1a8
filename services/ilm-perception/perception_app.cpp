#include "perception_app.hpp"

#include <chrono>
#include <sstream>
#include <thread>

#include "ilm/dds/convert.hpp"

namespace ilm {
namespace {

// An enumerator outside the IDL's: the core's filter counts it as unknown_type.
constexpr auto kUnknownType = static_cast<LandmarkType>(0xFF);

}  // namespace

PerceptionApp::PerceptionApp(dds::Participant& participant, const DetectionFilterConfig& filter_config,
                             const PerceptionAppConfig& config)
    : config_(config),
      filter_(filter_config),
      health_(participant, config.process_name, config.robot_id),
      landmarks_(participant, "landmarks"),
      odometry_(participant, "odometry") {
  observations_.reserve(filter_config.max_detections);
  if (config_.read_detections)
    detections_.emplace(
        participant, "detections",
        [this](const msg::Detections& s, const dds::fdds::SampleInfo&) { on_detections(s); },
        dds::for_robot(config_.robot_id));
}

void PerceptionApp::on_detections(const msg::Detections& sample) {
  health_.count_received();
  const double t = dds::to_seconds(sample.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  observations_.clear();
  for (const msg::LandmarkDetection& d : sample.items()) {
    const auto type = dds::from_msg(d.type());
    observations_.push_back({type ? *type : kUnknownType, {d.x(), d.y()}, d.confidence()});
  }
  const DetectionFilterResult& r = filter_.filter(t, observations_, DetectionFrame::Camera);
  if (r.status == FrameStatus::Accepted) publish_frame(sample.stamp(), sample.frame_id(), r.kept);
}

void PerceptionApp::process_frame(double t, unsigned long long frame_id,
                                  const std::vector<Observation>& detections, DetectionFrame frame) {
  health_.count_received();
  std::lock_guard<std::mutex> lock(mutex_);
  const DetectionFilterResult& r = filter_.filter(t, detections, frame);
  if (r.status == FrameStatus::Accepted) publish_frame(dds::to_stamp(t), frame_id, r.kept);
}

void PerceptionApp::publish_frame(const msg::TimeStamp& stamp, unsigned long long frame_id,
                                  const std::vector<Observation>& landmarks) {
  msg::Landmarks out;
  out.robot_id(config_.robot_id);
  out.stamp(stamp);
  out.frame_id(frame_id);
  out.items().reserve(landmarks.size());
  for (const Observation& o : landmarks) {
    msg::LandmarkDetection d;
    d.type(dds::to_msg(o.type));
    d.x(o.p_body.x());
    d.y(o.p_body.y());
    d.confidence(o.confidence);
    out.items().push_back(d);
  }
  // An accepted frame is published even when nothing survived: the solvers learn that the robot
  // looked and saw nothing usable, instead of waiting on a silent topic.
  if (landmarks_.write(out)) health_.count_published();
}

void PerceptionApp::publish_odometry(double t, const Odometry& odometry) {
  msg::Odometry out;
  out.robot_id(config_.robot_id);
  out.stamp(dds::to_stamp(t));
  out.v_forward(odometry.v_forward);
  out.v_side(odometry.v_side);
  out.yaw_rate(odometry.yaw_rate);
  if (odometry_.write(out)) ++odometry_published_;
}

std::string PerceptionApp::detail_locked() const {
  const DetectionFilterTotals& t = filter_.totals();
  std::ostringstream s;
  s << "backwards=" << t.frames_backwards << " stale=" << t.frames_stale;
  for (std::size_t i = 0; i < kDetectionDropCount; ++i)
    s << ' ' << to_string(static_cast<DetectionDrop>(i)) << '=' << t.dropped[i];
  if (!config_.read_detections) s << " odometry=" << odometry_published_;
  return s.str();
}

void PerceptionApp::publish_health(msg::HealthState state, const std::string& note) {
  unsigned long long dropped = 0;  // the filter counts them
  std::string detail;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dropped = filter_.totals().dropped_detections() + filter_.totals().dropped_frames();
    detail = note + "; " + detail_locked();
  }
  health_.publish(state, detail, dropped);
}

bool PerceptionApp::wait_for_subscriber(std::chrono::milliseconds timeout,
                                        const std::atomic<bool>& stop) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (landmarks_.matched() == 0) {
    if (stop || std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace ilm
