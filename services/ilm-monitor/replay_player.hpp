#pragma once
// `ilm-monitor --replay RUN_DIR_OR_MCAP --http ...`: the live view of a recorded run, with play,
// pause and a time slider (docs/web-view.md). It reads the run's run.mcap (ilm-monitor's
// recording of every topic, ilm/dds/mcap_recorder.hpp), decodes the channels the view shows
// (fused_state, sim/ground_truth, odometry, landmarks, pose_estimate, health, game_state) and
// feeds them to a WebView in the order and at the pace they arrived (their log times), from a
// thread of its own. Seeking backwards clears the view and feeds the run again up to the new
// time: the view then holds exactly what it held at that moment of the run.
//
// A message that does not decode is skipped and counted (malformed()); a file without any of
// those channels is refused with its name.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "ilm_msgs/ilm_msgs.h"

namespace ilm {

class WebView;

/// A run folder's run.mcap, or `path` itself when it is a file.
std::string replay_file(const std::string& path);

class ReplayPlayer {
 public:
  using Sample = std::variant<msg::FusedState, msg::GroundTruth, msg::Odometry, msg::Landmarks,
                              msg::PoseEstimate, msg::Health, msg::GameState>;
  struct Timed {
    double time;  ///< [s] when it arrived at the recording monitor (its log time)
    Sample sample;
  };

  /// Reads and decodes the recording; throws std::runtime_error naming the file.
  explicit ReplayPlayer(const std::string& path);
  ~ReplayPlayer();
  ReplayPlayer(const ReplayPlayer&) = delete;
  ReplayPlayer& operator=(const ReplayPlayer&) = delete;

  /// Starts feeding `view` (paused at the start when `paused`). Once.
  void start(WebView& view, bool paused);
  /// Stops feeding (before the view goes). The destructor does it too.
  void stop();
  /// The page's requests: {"op": "play"}, {"op": "pause"}, {"op": "seek", "time": s}; anything
  /// else, or a time outside the run, is ignored.
  void request(const nlohmann::json& request);
  /// {"start", "end", "time", "playing", "file"}: what the page's controls show.
  nlohmann::json status() const;
  /// The recording's time [s] the view is at.
  double time() const;

  double start_time() const { return start_; }
  double end_time() const { return end_; }
  std::size_t samples() const { return samples_.size(); }
  unsigned long long malformed() const { return malformed_; }

 private:
  void run();
  void feed_until(double t);  // with mutex_ held

  std::string file_;
  std::vector<Timed> samples_;
  unsigned long long malformed_ = 0;
  double start_ = 0.0, end_ = 0.0;
  WebView* view_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  // Read without the mutex (status(), time()): the view asks for them under its own lock, while
  // the feeding thread holds this mutex and takes the view's.
  std::atomic<double> position_{0.0};  // [s] the recording's time the view is at
  std::atomic<bool> playing_{false};
  std::size_t next_ = 0;  // the first sample not fed yet (mutex_)
  bool stop_ = false;     // (mutex_)
  std::thread thread_;
};

}  // namespace ilm
