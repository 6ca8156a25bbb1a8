#pragma once
// ilm-monitor's DDS side: reads every topic of one robot (and every process's health), keeps the
// run's statistics and records landmarks frames and odometry as a JSON-lines log that
// ilm-localize and ilm-log-player read back. Callbacks run on Fast DDS threads; one
// mutex guards the state, and snapshot() copies it out for the report, the figure and the view.
//
// With a team (MonitorConfig::team, `--team`), it also holds an ilm::dds::TeammatePoses reader of
// every robot of that team and keeps per robot its ground truth, its team/pose track and that
// track's accuracy (team_tracks.hpp). TeammatePoses is polled (it has no callback): a thread takes
// each robot's newest sample every kTeamPollPeriod, well within team/pose's 10 Hz.

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "error_series.hpp"
#include "frame_gaps.hpp"
#include "ilm/core/evaluation/run_statistics.hpp"
#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/pose2.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/team.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "team_tracks.hpp"

namespace ilm {

struct MonitorConfig {
  std::string robot_id = "robot1";
  std::string log_path;  ///< log.jsonl; empty: no recording
  std::string team;      ///< team whose team/pose to watch (all its robots); empty: no team reader
};

/// One process's latest health and the first one seen, for rates over the whole run.
struct ProcessStatus {
  msg::HealthState state = msg::HEALTH_STARTING;
  std::string detail;
  double first_stamp = 0.0, last_stamp = 0.0;  ///< [s] health stamps (system clock)
  unsigned long long first_received = 0, first_published = 0, first_dropped = 0;
  unsigned long long received = 0, published = 0, dropped = 0;
};

/// A hot swap seen at the monitor: the first estimate of another solver.
struct PoseSourceChange {
  double time = 0.0;  ///< [s] system clock, its arrival
  std::string solver;
  double gap_s = 0.0;  ///< [s] since the estimate before it (of any solver); 0 for the first
};

/// One change of the game as ilm-gamecontroller published it (game_state of the watched robot):
/// the report's `game_states` timeline.
struct GameStateChange {
  double time = 0.0;  ///< [s] arrival, system clock
  std::string state, phase, penalty;
  bool first_half = true, penalized = false, alive = false;
  int own_score = 0, opponent_score = 0;
  bool same_game(const GameStateChange& o) const {
    return state == o.state && phase == o.phase && penalty == o.penalty && first_half == o.first_half &&
           alive == o.alive && own_score == o.own_score && opponent_score == o.opponent_score;
  }
};

/// The newest fused_state of the watched robot, for the live view's robot line.
struct FusedView {
  double stamp = 0.0, arrival = 0.0;  ///< [s] its stamp, and its arrival (system clock)
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, theta)
  bool localized = false;
  std::string solver;  ///< of the last applied estimate; "" before the first
};

/// A team robot's localization as its team/pose samples went.
struct TeamLocalization {
  double change_stamp = 0.0;    ///< [s] of its first sample, or of its last change of `localized`
  bool localized = false;       ///< of its newest sample
  bool ever_localized = false;  ///< one of its samples was: not localized now is lost
};

/// A pose against the ground truth at its stamp.
struct PoseError {
  double position_m = 0.0, heading_deg = 0.0;
};
PoseError pose_error(const Pose2& estimate, const Pose2& truth);

/// Everything the report, the figure and the live view need, copied under the mutex.
struct MonitorSnapshot {
  RunStatistics stats;
  std::map<std::string, unsigned long long> counts;  ///< samples seen per topic
  std::map<std::string, unsigned long long> lost;    ///< samples lost per reliable topic
  std::map<std::string, ProcessStatus> processes;
  std::vector<std::pair<double, Odometry>> odometry;  ///< (stamp [s], velocities) in arrival order
  unsigned long long malformed = 0;                   ///< samples skipped as non-finite or unknown
  /// The fused position error per 100 ms of arrival (snapshot() only).
  ErrorSeries errors;
  unsigned long long recorded_frames = 0, recorded_odometry = 0;
  /// The solver of each run of pose_estimate samples (the first one included): (arrival [s]
  /// system clock, solver). pose_estimate is EXCLUSIVE, so the monitor, like fusion, sees only the
  /// primary solver's samples, and a change is a hot swap (a failover or a command).
  std::vector<PoseSourceChange> source_changes;
  /// [s] the longest time between two pose_estimate arrivals at the monitor: what fusion, which
  /// reads the same topic with the same QoS, went without an estimate (a failover's gap).
  double max_estimate_gap_s = 0.0;
  double last_estimate_arrival = 0.0;  ///< [s] system clock; 0 before the first
  /// Frames lost on the way to the monitor, per best-effort topic with a frame number.
  FrameGaps detections_gaps, landmarks_gaps;
  /// The team (empty: none watched), its robots that sent team/pose (snapshot() only), and the
  /// teammates the reader held at the last MonitorApp::sample_team() with their ages.
  std::string team;
  std::map<std::string, TeamRobotTrack> team_robots;
  std::vector<std::string> team_members;  ///< robot ids that sent team/pose (counters() too)
  std::vector<Teammate> teammates;
  /// The game's timeline (empty without a GameController): a change per entry.
  std::vector<GameStateChange> game_states;
  /// The newest fused_state (none before the first), the arrival [s] of the last change of its
  /// `localized` (or of the first sample), and, in simulation, the error of the newest localized
  /// one against the truth at its stamp (none without ground truth, or while not localized).
  std::optional<FusedView> fused;
  double localized_change = 0.0;
  std::optional<PoseError> fused_error;
  /// Per team robot: when its `localized` on team/pose last changed, and the error of its newest
  /// team/pose against its truth at that stamp (counters() only).
  std::map<std::string, TeamLocalization> team_localization;
  std::map<std::string, PoseError> team_errors;
};

/// The topics the monitor reads, in report order; the reliable ones are checked for lost samples.
const std::vector<std::string>& monitored_topics();

class MonitorApp {
 public:
  MonitorApp(dds::Participant& participant, const MonitorConfig& config);
  ~MonitorApp();
  MonitorApp(const MonitorApp&) = delete;
  MonitorApp& operator=(const MonitorApp&) = delete;

  MonitorSnapshot snapshot() const;
  /// Light copy for the once-a-second view: counts, processes, the newest fused state and error,
  /// and the team's newest poses.
  MonitorSnapshot counters() const;
  /// Flushes and closes the recording (the report is written from a snapshot afterwards).
  void close_log();
  /// The teammates the team reader holds at `now` [s, system clock] (none without a team), kept
  /// for the snapshots; their ages count for each robot's max_age_s. Called once a second.
  std::vector<Teammate> sample_team(double now);

  static constexpr std::chrono::milliseconds kTeamPollPeriod{20};

 private:
  void count(const std::string& topic);
  /// A sample's source timestamp [s, system clock]; NaN when its writer sent none.
  static double written_at(const dds::fdds::SampleInfo& info);
  void on_detections(const msg::Detections& s, const dds::fdds::SampleInfo& info);
  void on_camera_detections(const msg::CameraDetections& s, const dds::fdds::SampleInfo& info);
  /// Either of the two: one frame from the camera, `stamp` [s] its observation.
  void on_camera_frame(const std::string& topic, unsigned long long frame_id, double stamp,
                       const dds::fdds::SampleInfo& info);
  void on_landmarks(const msg::Landmarks& s, const dds::fdds::SampleInfo& info);
  void on_odometry(const msg::Odometry& s);
  void on_estimate(const msg::PoseEstimate& s, const dds::fdds::SampleInfo& info);
  void on_fused(const msg::FusedState& s, const dds::fdds::SampleInfo& info);
  void on_truth(const msg::GroundTruth& s);
  void on_health(const msg::Health& s);
  void on_game_state(const msg::GameState& s);
  void take_team(const std::vector<Teammate>& held, bool snapshot);
  void poll_team();

  MonitorConfig config_;
  mutable std::mutex mutex_;
  MonitorSnapshot state_;
  TeamTracks team_tracks_;
  std::ofstream log_;
  // Readers last: destroyed first, so no callback runs into a half-destroyed app.
  dds::Reader<msg::Detections, msg::DetectionsPubSubType> detections_;
  dds::Reader<msg::CameraDetections, msg::CameraDetectionsPubSubType> camera_detections_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::GroundTruth, msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::Health, msg::HealthPubSubType> health_;
  dds::Reader<msg::GameState, msg::GameStatePubSubType> game_state_;
  // The team reader and its poller: stopped and destroyed first, in the destructor.
  std::unique_ptr<dds::TeammatePoses> team_;
  std::mutex poll_mutex_;
  std::condition_variable poll_wake_;
  bool poll_stop_ = false;  // guarded by poll_mutex_
  std::thread poll_thread_;
};

}  // namespace ilm
