#include "log_player.hpp"

#include <fstream>
#include <stdexcept>

namespace ilm {

LogPlayer::LogPlayer(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the log");
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    recording::Record record;
    if (const auto error = recording::parse_line(line, record))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + *error);
    if (record.kind == recording::Record::Kind::Ignored) continue;
    // Camera frames (pixels) would go on camera_detections, which ilm-perception projects; the player
    // does not publish them yet (docs/camera.md).
    if (record.kind == recording::Record::Kind::CameraFrame)
      throw std::runtime_error(
          path + ":" + std::to_string(number) +
          ": a camera frame (pixels): not replayed yet; ilm-localize --robot FILE reads it");
    if (record.kind == recording::Record::Kind::Frame) ++frames_;
    records_.push_back(std::move(record));
  }
}

void LogPlayer::start(LogPlayerApp& app, bool as_fast_as_possible,
                      std::chrono::milliseconds wait_for_subscriber) {
  thread_ = std::thread([this, &app, as_fast_as_possible, wait_for_subscriber] {
    run(app, as_fast_as_possible, wait_for_subscriber);
  });
}

void LogPlayer::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool LogPlayer::sleep_until(std::chrono::steady_clock::time_point until) {
  std::unique_lock<std::mutex> lock(mutex_);
  return !wake_.wait_until(lock, until, [this] { return stop_.load(); });
}

void LogPlayer::run(LogPlayerApp& app, bool as_fast_as_possible,
                    std::chrono::milliseconds wait_for_subscriber) {
  app.wait_for_subscriber(wait_for_subscriber, stop_);  // plays on without one after the timeout
  const auto start = std::chrono::steady_clock::now();
  const double t0 = records_.empty()                                          ? 0.0
                    : records_.front().kind == recording::Record::Kind::Frame ? records_.front().frame.t
                                                                              : records_.front().odometry.t;
  unsigned long long frame_id = 0;
  for (const recording::Record& r : records_) {
    if (stop_) return;
    const bool is_frame = r.kind == recording::Record::Kind::Frame;
    const double t = is_frame ? r.frame.t : r.odometry.t;
    // Original timing: each record at its offset from the first one. A log whose time steps back
    // plays that record at once (and ilm-perception drops a frame that went backwards).
    if (!as_fast_as_possible && t > t0 &&
        !sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(t - t0))))
      return;
    if (is_frame)
      app.publish_frame(t, ++frame_id, r.frame.landmarks);
    else
      app.publish_odometry(t, r.odometry.odometry);
  }
  finished_ = true;
}

}  // namespace ilm
