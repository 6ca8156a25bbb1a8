#pragma once
// The monitor's live view in a browser (`ilm-monitor --http ADDRESS:PORT`, docs/web-view.md) and
// for Foxglove Studio (`--foxglove ADDRESS:PORT`, foxglove_channels.hpp):
// one page, served by the monitor itself (services/ilm-monitor/web/, embedded at build time: no
// CDN, nothing from the internet at a venue), and a WebSocket at /live that pushes the field once
// and then, 20 times a second, the robot's state: fused pose and covariance, the truth in
// simulation, the odometry-only pose, the newest frame's detections placed by its estimate and
// joined to the landmark each was matched to, the active solver, the processes' health, the
// teammates' shared poses and the events (relocalized, penalized, a solver switch, lost).
//
// It has readers of its own on the monitor's participant (the report's MonitorApp is untouched
// by it), holds only the newest of everything, and the server drops updates for a client that
// falls behind (ilm/web/web_server.hpp), so the page shows the present, never a backlog.
//
// The matching shown is re-derived: the frame's observations solved once more by ILM (paper,
// "Iterative Landmark Matching") from the frame's own estimate, which converges at once to the
// estimate's matching; an observation it leaves out (unmatched, or dropped as an outlier) is shown
// rejected.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "foxglove_channels.hpp"
#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/team.hpp"
#include "ilm/web/foxglove_server.hpp"
#include "ilm/web/web_server.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct WebViewConfig {
  std::optional<web::HttpAddress> page;      ///< the page and /live; none: no page
  std::optional<web::HttpAddress> foxglove;  ///< the Foxglove WebSocket server; none: none
  std::string robot_id = "robot1";
  std::string team;             ///< teammates' team/pose to show; empty: none
  double update_rate = 20.0;    ///< [Hz] state pushes while a page is open
  std::size_t max_events = 30;  ///< the newest events kept for a page that opens later
  /// A replay (replay_player.hpp): the recording's time for events and the state, the player's
  /// status in every state ("replay": start, end, time, playing), and the page's requests
  /// ({"op": "play" | "pause" | "seek", "time": s}) handed to it. Unset: live.
  std::function<double()> clock;
  std::function<nlohmann::json()> replay_status;
  std::function<void(const nlohmann::json&)> on_request;
};

/// The JSON texts the page reads (exposed for tests of their content).
std::string field_message(const FieldMap& map);

class WebView {
 public:
  /// Starts serving at once. A server whose address cannot be had (a port in use) is left out
  /// with a warning naming it; the other still serves. `participant` null: no readers of its own,
  /// the samples come from take() (a replay).
  WebView(dds::Participant* participant, const FieldMap& map, WebViewConfig config);
  ~WebView();
  WebView(const WebView&) = delete;
  WebView& operator=(const WebView&) = delete;

  /// The page's port (0 without a page) and the Foxglove server's (0 without one).
  int port() const { return server_ ? server_->port() : 0; }
  int foxglove_port() const { return foxglove_ ? foxglove_->port() : 0; }
  /// The state message of now (what the next push sends).
  std::string state_message();

  /// A sample, as the readers hand them over (a replay calls these; thread-safe). Another
  /// robot's are ignored; health is every process's.
  void take(const msg::FusedState& s);
  void take(const msg::GroundTruth& s);
  void take(const msg::Odometry& s);
  void take(const msg::Landmarks& s);
  void take(const msg::PoseEstimate& s);
  void take(const msg::Health& s);
  void take(const msg::GameState& s);
  /// Forgets every sample and event (a replay seeking backwards feeds them again).
  void clear();

 private:
  struct Event {
    double time;
    std::string kind, text;
  };
  double now() const { return config_.clock ? config_.clock() : dds::now_seconds(); }
  /// The newest frame that has its estimate, its detections placed by it (with mutex_ held).
  struct FrameView {
    unsigned long long id = 0;
    std::string status, solver;
    std::optional<Pose2> estimate;
    double stamp = 0.0;
    std::vector<foxglove::PlacedDetection> detections;
  };
  std::optional<FrameView> frame_view();
  void add_event(const std::string& kind, const std::string& text);  // with mutex_ held
  void push_loop();
  void publish_foxglove();

  FieldMap map_;
  WebViewConfig config_;
  std::string field_json_;
  IterativeSolver solver_;  // re-derives a frame's matching (under mutex_)
  mutable std::mutex mutex_;
  std::optional<msg::FusedState> fused_;
  std::deque<msg::GroundTruth> truths_;  // the last 2 s, to find the truth at the fused stamp
  std::optional<Pose2> odometry_pose_;   // dead reckoning from the first true (else fused) pose
  double odometry_stamp_ = 0.0;
  std::map<unsigned long long, msg::Landmarks> frames_;  // the newest few, until their estimate
  std::optional<msg::PoseEstimate> estimate_;
  std::optional<msg::Landmarks> estimate_frame_;
  std::map<std::string, msg::Health> processes_;
  std::optional<msg::GameState> game_;
  std::deque<Event> events_;
  std::unique_ptr<web::WebServer> server_;
  std::unique_ptr<web::FoxgloveServer> foxglove_;
  // What went to Foxglove last, so that each message leaves once (pusher thread only).
  double foxglove_fused_stamp_ = -1.0;
  unsigned long long foxglove_frame_ = 0;
  std::unique_ptr<dds::TeammatePoses> team_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread pusher_;
  // Readers last: destroyed first, so no callback runs into the members above. None in a replay.
  std::optional<dds::Reader<msg::FusedState, msg::FusedStatePubSubType>> fused_reader_;
  std::optional<dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType>> truth_reader_;
  std::optional<dds::Reader<msg::Odometry, msg::OdometryPubSubType>> odometry_reader_;
  std::optional<dds::Reader<msg::Landmarks, msg::LandmarksPubSubType>> landmarks_reader_;
  std::optional<dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType>> estimate_reader_;
  std::optional<dds::Reader<msg::Health, msg::HealthPubSubType>> health_reader_;
  std::optional<dds::Reader<msg::GameState, msg::GameStatePubSubType>> game_reader_;
};

}  // namespace ilm
