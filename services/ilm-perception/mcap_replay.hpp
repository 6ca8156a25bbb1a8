#pragma once
// ilm-perception --replay FILE.mcap: a recording's frames played through the perception app on a
// thread of their own, in the file's order at its own pace (each record at its stamp's offset from
// the first one), or as fast as possible. Frames and camera frames go through the app's filter and
// projection and out on `landmarks`; odometry goes out on `odometry`, as ilm-log-player does, so that
// the solvers and fusion downstream run on the recording as they run on a live robot.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "ilm/mcap_log/mcap_log.hpp"
#include "perception_app.hpp"

namespace ilm {

class McapReplay {
 public:
  /// Reads the whole recording; throws std::runtime_error naming the file when it is malformed or
  /// holds no frames.
  McapReplay(const std::string& path, const mcap_log::McapLogOptions& options);
  ~McapReplay() { stop(); }
  McapReplay(const McapReplay&) = delete;
  McapReplay& operator=(const McapReplay&) = delete;

  /// Starts the thread: it waits up to `wait_for_subscriber` for a `landmarks` reader, then plays.
  void start(PerceptionApp& app, bool as_fast_as_possible, std::chrono::milliseconds wait_for_subscriber);
  void stop();
  bool finished() const { return finished_; }
  const mcap_log::McapLog& log() const { return log_; }

 private:
  void run(PerceptionApp& app, bool as_fast_as_possible, std::chrono::milliseconds wait_for_subscriber);
  bool sleep_until(std::chrono::steady_clock::time_point until);  // false: stop() was called

  mcap_log::McapLog log_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stop_{false}, finished_{false};
};

}  // namespace ilm
