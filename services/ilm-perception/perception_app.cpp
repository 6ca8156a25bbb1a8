#include "perception_app.hpp"

#include <spdlog/spdlog.h>

#include <sstream>
#include <thread>

#include "ilm/dds/convert.hpp"

namespace ilm {
namespace {

// An enumerator outside the IDL's: the core's filter counts it as unknown_type.
constexpr auto kUnknownType = static_cast<LandmarkType>(0xFF);

std::vector<Observation> with_capacity(std::size_t n) {
  std::vector<Observation> out;
  out.reserve(n);
  return out;
}

/// A warning for the first malformed camera frame of each kind and then every 100th, so that a
/// misconfigured camera is seen in the log without flooding it.
bool worth_a_warning(unsigned long long count) {
  return count == 1 || count % 100 == 0;
}

}  // namespace

PerceptionApp::PerceptionApp(dds::Participant& participant, const DetectionFilterConfig& filter_config,
                             const PerceptionAppConfig& config)
    : config_(config),
      filter_(filter_config),
      projector_(config.projection, config.robot),
      observations_(with_capacity(filter_config.max_detections)),
      health_(participant, config.process_name, config.robot_id),
      landmarks_(participant, "landmarks") {
  if (config_.replay) {
    odometry_.emplace(participant, "odometry");
    return;
  }
  detections_.emplace(
      participant, "detections",
      [this](const msg::Detections& s, const dds::fdds::SampleInfo&) { on_detections(s); },
      dds::for_robot(config_.robot_id));
  camera_detections_.emplace(
      participant, "camera_detections",
      [this](const msg::CameraDetections& s, const dds::fdds::SampleInfo&) { on_camera_detections(s); },
      dds::for_robot(config_.robot_id));
}

void PerceptionApp::on_detections(const msg::Detections& sample) {
  health_.count_received();
  std::lock_guard<std::mutex> lock(mutex_);
  observations_.clear();
  for (const msg::LandmarkDetection& d : sample.items()) {
    const auto type = dds::from_msg(d.type());
    observations_.push_back(dds::observation_of(d, type ? *type : kUnknownType));
  }
  filter_and_publish_locked(sample.stamp(), sample.frame_id(), DetectionFrame::Camera);
}

void PerceptionApp::on_camera_detections(const msg::CameraDetections& sample) {
  health_.count_received();
  std::lock_guard<std::mutex> lock(mutex_);
  ++camera_totals_.frames;
  if (const auto error = dds::from_msg(sample, camera_frame_)) {
    const unsigned long long n = ++camera_totals_.malformed[static_cast<std::size_t>(error->fault)];
    if (worth_a_warning(n))
      spdlog::warn("camera_detections frame {} dropped ({} #{}): {}", sample.frame_id(),
                   to_string(error->fault), n, error->reason);
    return;
  }
  if (!camera_frame_.camera_pose && !config_.robot) {
    if (worth_a_warning(++camera_totals_.no_robot))
      spdlog::warn(
          "camera_detections frame {} dropped (#{}): it gives head and torso angles, which need the "
          "robot's chain: start ilm-perception with --robot FILE (config/robot/)",
          sample.frame_id(), camera_totals_.no_robot);
    return;
  }
  project_and_publish_locked(sample.stamp(), sample.frame_id());
}

void PerceptionApp::project_and_publish_locked(const msg::TimeStamp& stamp, unsigned long long frame_id) {
  // The model and pose were checked before; the projector refuses nothing else as a whole.
  if (const auto error = projector_.project(camera_frame_, observations_)) {
    ++camera_totals_.malformed[static_cast<std::size_t>(dds::CameraSampleFault::BadModel)];
    spdlog::warn("camera_detections frame {} dropped: {}", frame_id, *error);
    return;
  }
  filter_and_publish_locked(stamp, frame_id, DetectionFrame::Body);
}

void PerceptionApp::replay_frame(const recording::FrameRecord& frame, unsigned long long frame_id) {
  health_.count_received();
  std::lock_guard<std::mutex> lock(mutex_);
  observations_ = frame.landmarks;
  filter_and_publish_locked(dds::to_stamp(frame.t), frame_id, DetectionFrame::Body);
}

void PerceptionApp::replay_camera_frame(const recording::CameraFrameRecord& frame,
                                        unsigned long long frame_id) {
  health_.count_received();
  std::lock_guard<std::mutex> lock(mutex_);
  ++camera_totals_.frames;
  camera_frame_ = frame.frame;
  if (!camera_frame_.camera_pose && !config_.robot) {
    if (worth_a_warning(++camera_totals_.no_robot))
      spdlog::warn("recorded camera frame {} dropped (#{}): head and torso angles need --robot FILE",
                   frame_id, camera_totals_.no_robot);
    return;
  }
  project_and_publish_locked(dds::to_stamp(frame.t), frame_id);
}

void PerceptionApp::replay_odometry(const recording::OdometryRecord& odometry) {
  if (odometry_)
    odometry_->write(dds::to_msg(odometry.odometry, config_.robot_id, dds::to_stamp(odometry.t)));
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

void PerceptionApp::filter_and_publish_locked(const msg::TimeStamp& stamp, unsigned long long frame_id,
                                              DetectionFrame frame) {
  const DetectionFilterResult& r = filter_.filter(dds::to_seconds(stamp), observations_, frame);
  if (r.status == FrameStatus::Accepted) publish_frame(stamp, frame_id, r.kept);
}

void PerceptionApp::publish_frame(const msg::TimeStamp& stamp, unsigned long long frame_id,
                                  const std::vector<Observation>& landmarks) {
  msg::Landmarks out;
  out.robot_id(config_.robot_id);
  out.stamp(stamp);
  out.frame_id(frame_id);
  out.items().reserve(landmarks.size());
  for (const Observation& o : landmarks) out.items().push_back(dds::to_msg(o));
  // An accepted frame is published even when nothing survived: the solvers learn that the robot
  // looked and saw nothing usable, instead of waiting on a silent topic.
  if (landmarks_.write(out)) health_.count_published();
}

unsigned long long PerceptionApp::camera_dropped_locked() const {
  unsigned long long n = camera_totals_.no_robot + projector_.counts().refused_total();
  for (const auto m : camera_totals_.malformed) n += m;
  return n;
}

std::string PerceptionApp::detail_locked() const {
  const DetectionFilterTotals& t = filter_.totals();
  std::ostringstream s;
  s << "backwards=" << t.frames_backwards << " stale=" << t.frames_stale;
  for (std::size_t i = 0; i < kDetectionDropCount; ++i)
    s << ' ' << to_string(static_cast<DetectionDrop>(i)) << '=' << t.dropped[i];
  // camera_detections: frames, whole frames dropped by reason, pixels projected and refused by reason.
  const camera::ProjectionCounts& p = projector_.counts();
  s << " camera_frames=" << camera_totals_.frames;
  for (std::size_t i = 0; i < dds::kCameraSampleFaultCount; ++i)
    s << ' ' << to_string(static_cast<dds::CameraSampleFault>(i)) << '=' << camera_totals_.malformed[i];
  s << " camera_no_robot=" << camera_totals_.no_robot << " pixels_projected=" << p.projected;
  for (int i = 0; i < camera::kRefusalCount; ++i)
    s << ' ' << camera::to_string(static_cast<camera::Refusal>(i)) << '='
      << p.refused[static_cast<std::size_t>(i)];
  return s.str();
}

void PerceptionApp::publish_health(msg::HealthState state, const std::string& note) {
  unsigned long long dropped = 0;  // the filter and the projection count them
  std::string detail;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dropped =
        filter_.totals().dropped_detections() + filter_.totals().dropped_frames() + camera_dropped_locked();
    detail = note + "; " + detail_locked();
  }
  health_.publish(state, detail, dropped);
}

}  // namespace ilm
