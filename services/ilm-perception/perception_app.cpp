#include "perception_app.hpp"

#include <sstream>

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

}  // namespace

PerceptionApp::PerceptionApp(dds::Participant& participant, const DetectionFilterConfig& filter_config,
                             const PerceptionAppConfig& config)
    : config_(config),
      filter_(filter_config),
      observations_(with_capacity(filter_config.max_detections)),
      health_(participant, config.process_name, config.robot_id),
      landmarks_(participant, "landmarks"),
      detections_(
          participant, "detections",
          [this](const msg::Detections& s, const dds::fdds::SampleInfo&) { on_detections(s); },
          dds::for_robot(config_.robot_id)) {}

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

std::string PerceptionApp::detail_locked() const {
  const DetectionFilterTotals& t = filter_.totals();
  std::ostringstream s;
  s << "backwards=" << t.frames_backwards << " stale=" << t.frames_stale;
  for (std::size_t i = 0; i < kDetectionDropCount; ++i)
    s << ' ' << to_string(static_cast<DetectionDrop>(i)) << '=' << t.dropped[i];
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

}  // namespace ilm
