#include "mcap_replay.hpp"

namespace ilm {
namespace {

double time_of(const recording::Record& r) {
  switch (r.kind) {
    case recording::Record::Kind::Frame:
      return r.frame.t;
    case recording::Record::Kind::CameraFrame:
      return r.camera_frame.t;
    default:
      return r.odometry.t;
  }
}

}  // namespace

McapReplay::McapReplay(const std::string& path, const mcap_log::McapLogOptions& options)
    : log_(mcap_log::read_mcap_log(path, options)) {}

void McapReplay::start(PerceptionApp& app, bool as_fast_as_possible,
                       std::chrono::milliseconds wait_for_subscriber) {
  thread_ = std::thread([this, &app, as_fast_as_possible, wait_for_subscriber] {
    run(app, as_fast_as_possible, wait_for_subscriber);
  });
}

void McapReplay::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool McapReplay::sleep_until(std::chrono::steady_clock::time_point until) {
  std::unique_lock<std::mutex> lock(mutex_);
  return !wake_.wait_until(lock, until, [this] { return stop_.load(); });
}

void McapReplay::run(PerceptionApp& app, bool as_fast_as_possible,
                     std::chrono::milliseconds wait_for_subscriber) {
  app.wait_for_subscriber(wait_for_subscriber, stop_);  // plays on without one after the timeout
  const auto start = std::chrono::steady_clock::now();
  const double t0 = log_.records.empty() ? 0.0 : time_of(log_.records.front());
  unsigned long long frame_id = 0;
  for (const recording::Record& r : log_.records) {
    if (stop_) return;
    const double t = time_of(r);
    // The recording's pace: each record at its offset from the first one; one whose time steps
    // back plays at once (and the filter drops a frame that went backwards).
    if (!as_fast_as_possible && t > t0 &&
        !sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(t - t0))))
      return;
    if (r.kind == recording::Record::Kind::Frame)
      app.replay_frame(r.frame, ++frame_id);
    else if (r.kind == recording::Record::Kind::CameraFrame)
      app.replay_camera_frame(r.camera_frame, ++frame_id);
    else if (r.kind == recording::Record::Kind::Odometry)
      app.replay_odometry(r.odometry);
  }
  finished_ = true;
}

}  // namespace ilm
