#pragma once
// The monitor's live view in a browser (`ilm-monitor --http ADDRESS:PORT`, docs/web-view.md):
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
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ilm/core/estimation/iterative_solver.hpp"
#include "ilm/core/model/field_map.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/team.hpp"
#include "ilm/web/web_server.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm {

struct WebViewConfig {
  web::HttpAddress address;
  std::string robot_id = "robot1";
  std::string team;             ///< teammates' team/pose to show; empty: none
  double update_rate = 20.0;    ///< [Hz] state pushes while a page is open
  std::size_t max_events = 30;  ///< the newest events kept for a page that opens later
};

/// The JSON texts the page reads (exposed for tests of their content).
std::string field_message(const FieldMap& map);

class WebView {
 public:
  /// Starts serving at once; throws std::runtime_error naming the address when it cannot.
  WebView(dds::Participant& participant, const FieldMap& map, WebViewConfig config);
  ~WebView();
  WebView(const WebView&) = delete;
  WebView& operator=(const WebView&) = delete;

  int port() const { return server_->port(); }
  web::WebServerCounts counts() const { return server_->counts(); }
  /// The state message of now (what the next push sends).
  std::string state_message();

 private:
  struct Event {
    double time;
    std::string kind, text;
  };
  void on_fused(const msg::FusedState& s);
  void on_truth(const msg::GroundTruth& s);
  void on_odometry(const msg::Odometry& s);
  void on_landmarks(const msg::Landmarks& s);
  void on_estimate(const msg::PoseEstimate& s);
  void on_health(const msg::Health& s);
  void on_game_state(const msg::GameState& s);
  void add_event(const std::string& kind, const std::string& text);  // with mutex_ held
  void push_loop();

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
  std::unique_ptr<dds::TeammatePoses> team_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread pusher_;
  // Readers last: destroyed first, so no callback runs into the members above.
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_reader_;
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_reader_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_reader_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_reader_;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimate_reader_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_reader_;
  dds::Reader<msg::GameState, msg::GameStatePubSubType> game_reader_;
};

}  // namespace ilm
