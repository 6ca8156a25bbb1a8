#pragma once
// A recorded JSON-lines log (docs/tools.md; ilm/recording/jsonl_log.hpp) played through the app on
// its own thread: frames to `detections`, numbered from 1 in file order, odometry lines to
// `odometry`, each at the log's own pace or as fast as possible.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ilm/recording/jsonl_log.hpp"
#include "log_player_app.hpp"

namespace ilm {

class LogPlayer {
 public:
  /// Reads the whole log; throws std::runtime_error naming the file and line of a malformed record.
  explicit LogPlayer(const std::string& path);
  ~LogPlayer() { stop(); }
  LogPlayer(const LogPlayer&) = delete;
  LogPlayer& operator=(const LogPlayer&) = delete;

  /// Starts the thread. It first waits up to `wait_for_subscriber` for a `detections` reader (frames
  /// published before discovery would be lost), then plays every record.
  void start(LogPlayerApp& app, bool as_fast_as_possible, std::chrono::milliseconds wait_for_subscriber);
  /// Interrupts a sleep between records and joins the thread.
  void stop();
  bool finished() const { return finished_; }

  std::size_t frames() const { return frames_; }
  std::size_t odometry_samples() const { return records_.size() - frames_; }

 private:
  void run(LogPlayerApp& app, bool as_fast_as_possible, std::chrono::milliseconds wait_for_subscriber);
  /// Sleeps until `until`; false when stop() was called.
  bool sleep_until(std::chrono::steady_clock::time_point until);

  std::vector<recording::Record> records_;  // frames and odometry only, in file order
  std::size_t frames_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stop_{false}, finished_{false};
};

}  // namespace ilm
