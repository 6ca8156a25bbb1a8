#pragma once
// --replay FILE: feeds a recorded JSON-lines log (docs/tools.md; ilm/recording/jsonl_log.hpp) through
// the app on its own thread: frames (body frame, so no camera transform) through the filter to
// `landmarks`, odometry lines to `odometry`, either at the log's own pace or as fast as possible.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ilm/recording/jsonl_log.hpp"
#include "perception_app.hpp"

namespace ilm {

class Replay {
 public:
  /// Reads the whole log; throws std::runtime_error naming the file and line of a malformed record.
  explicit Replay(const std::string& path);
  ~Replay() { stop(); }
  Replay(const Replay&) = delete;
  Replay& operator=(const Replay&) = delete;

  /// Starts the thread. It first waits up to `wait_for_subscriber` for a `landmarks` reader (frames
  /// published before discovery would be lost), then plays every record.
  void start(PerceptionApp& app, bool as_fast_as_possible, std::chrono::milliseconds wait_for_subscriber);
  /// Interrupts a sleep between records and joins the thread.
  void stop();
  bool finished() const { return finished_; }

  std::size_t frames() const { return frames_; }
  std::size_t odometry_samples() const { return records_.size() - frames_; }

 private:
  void run(PerceptionApp& app, bool as_fast_as_possible, std::chrono::milliseconds wait_for_subscriber);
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
