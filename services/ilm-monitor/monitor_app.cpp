#include "monitor_app.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "ilm/dds/convert.hpp"
#include "ilm/dds/game_state.hpp"
#include "ilm/recording/jsonl_log.hpp"

namespace ilm {
namespace {

using Info = dds::fdds::SampleInfo;

}  // namespace

PoseError pose_error(const Pose2& estimate, const Pose2& truth) {
  return {std::hypot(estimate.x - truth.x, estimate.y - truth.y),
          std::abs(wrap_angle(estimate.theta - truth.theta)) * 180.0 / M_PI};
}

const std::vector<std::string>& monitored_topics() {
  static const std::vector<std::string> topics{
      "detections",    "camera_detections", "landmarks",        "odometry",
      "pose_estimate", "fused_state",       "sim/ground_truth", "health"};
  return topics;
}

MonitorApp::MonitorApp(dds::Participant& participant, const MonitorConfig& config)
    : config_(config),
      detections_(
          participant, "detections",
          [this](const msg::Detections& s, const Info& info) { on_detections(s, info); },
          dds::for_robot(config.robot_id)),
      camera_detections_(
          participant, "camera_detections",
          [this](const msg::CameraDetections& s, const Info& info) { on_camera_detections(s, info); },
          dds::for_robot(config.robot_id)),
      landmarks_(
          participant, "landmarks",
          [this](const msg::Landmarks& s, const Info& info) { on_landmarks(s, info); },
          dds::for_robot(config.robot_id)),
      odometry_(
          participant, "odometry", [this](const msg::Odometry& s, const Info&) { on_odometry(s); },
          dds::for_robot(config.robot_id)),
      estimates_(
          participant, "pose_estimate",
          [this](const msg::PoseEstimate& s, const Info& info) { on_estimate(s, info); },
          dds::for_robot(config.robot_id)),
      fused_(
          participant, "fused_state",
          [this](const msg::FusedState& s, const Info& info) { on_fused(s, info); },
          dds::for_robot(config.robot_id)),
      // Every robot's truth with a team (its team/pose track's accuracy), and every process's health.
      truth_(participant, "sim/ground_truth",
             [this](const msg::GroundTruth& s, const Info&) { on_truth(s); }),
      health_(participant, "health", [this](const msg::Health& s, const Info&) { on_health(s); }),
      game_state_(
          participant, "game_state", [this](const msg::GameState& s, const Info&) { on_game_state(s); },
          dds::for_robot(config.robot_id)) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& topic : monitored_topics()) state_.counts[topic] = 0;
  // Opened after the readers exist but before any callback can write (they take the mutex).
  if (!config_.log_path.empty()) {
    log_.open(config_.log_path, std::ios::trunc);
    if (!log_) throw std::runtime_error("cannot write " + config_.log_path);
  }
  if (config_.team.empty()) return;
  state_.team = config_.team;
  state_.counts["team/pose"] = 0;
  // Own robot "": every robot of the team, the monitored one included (a bench monitor).
  team_ = std::make_unique<dds::TeammatePoses>(participant, config_.team, "");
  poll_thread_ = std::thread([this] { poll_team(); });
}

MonitorApp::~MonitorApp() {
  if (poll_thread_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(poll_mutex_);
      poll_stop_ = true;
    }
    poll_wake_.notify_all();
    poll_thread_.join();
  }
  team_.reset();  // before the other readers and the state its samples go into
}

void MonitorApp::poll_team() {
  std::unique_lock<std::mutex> lock(poll_mutex_);
  while (!poll_wake_.wait_for(lock, kTeamPollPeriod, [this] { return poll_stop_; })) {
    lock.unlock();
    take_team(team_->latest(), /*snapshot=*/false);
    lock.lock();
  }
}

void MonitorApp::take_team(const std::vector<Teammate>& held, bool snapshot) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Teammate& mate : held)
    if (team_tracks_.add_team_pose(mate.sample)) {
      const auto [it, fresh] = state_.team_localization.try_emplace(mate.sample.robot_id);
      TeamLocalization& l = it->second;
      if (fresh || l.localized != mate.sample.localized) l.change_stamp = mate.sample.stamp;
      l.localized = mate.sample.localized;
      l.ever_localized = l.ever_localized || mate.sample.localized;
      count("team/pose");
      if (std::find(state_.team_members.begin(), state_.team_members.end(), mate.sample.robot_id) ==
          state_.team_members.end()) {
        state_.team_members.push_back(mate.sample.robot_id);
        std::sort(state_.team_members.begin(), state_.team_members.end());
      }
    }
  team_tracks_.note_held(held, snapshot);
  if (snapshot) state_.teammates = held;
}

std::vector<Teammate> MonitorApp::sample_team(double now) {
  if (!team_) return {};
  std::vector<Teammate> held = team_->latest(now);
  take_team(held, /*snapshot=*/true);
  return held;
}

double MonitorApp::written_at(const Info& info) {
  // The writer's clock when it wrote the sample: this machine's in simulation, where latencies are
  // measured; another vendor's writer may send none (0).
  return info.source_timestamp.to_ns() > 0 ? 1e-9 * static_cast<double>(info.source_timestamp.to_ns())
                                           : std::numeric_limits<double>::quiet_NaN();
}

void MonitorApp::count(const std::string& topic) {
  ++state_.counts[topic];
}

void MonitorApp::on_detections(const msg::Detections& s, const Info& info) {
  on_camera_frame("detections", s.frame_id(), dds::to_seconds(s.stamp()), info);
}

// A camera frame (pixels) is the same frame as `detections` for the latency breakdown and the loss:
// a robot sends one or the other, with one frame_id sequence.
void MonitorApp::on_camera_detections(const msg::CameraDetections& s, const Info& info) {
  on_camera_frame("camera_detections", s.frame_id(), dds::to_seconds(s.stamp()), info);
}

void MonitorApp::on_camera_frame(const std::string& topic, unsigned long long frame_id, double stamp,
                                 const Info& info) {
  const double arrival = dds::now_seconds(), written = written_at(info);
  std::lock_guard<std::mutex> lock(mutex_);
  count(topic);
  state_.detections_gaps.add(frame_id);
  state_.stats.add_detections_arrival(stamp, arrival);
  state_.stats.add_write(RunStatistics::Stage::kDetections, stamp, written);
  state_.stats.add_frame_input_write(frame_id, written);
}

void MonitorApp::on_landmarks(const msg::Landmarks& s, const Info& info) {
  const double arrival = dds::now_seconds(), t = dds::to_seconds(s.stamp());
  recording::FrameRecord frame;
  frame.t = t;
  bool ok = dds::from_msg(s, frame.landmarks);
  for (const auto& o : frame.landmarks)
    ok = ok && std::isfinite(o.p_body.x()) && std::isfinite(o.p_body.y()) && std::isfinite(o.confidence);
  std::lock_guard<std::mutex> lock(mutex_);
  count("landmarks");
  state_.landmarks_gaps.add(s.frame_id());
  state_.stats.add_frame(s.frame_id(), t, arrival);
  state_.stats.add_write(RunStatistics::Stage::kLandmarks, t, written_at(info));
  // A frame with an unknown type or a NaN would be a malformed line for every reader of the log.
  if (!ok) {
    ++state_.malformed;
    return;
  }
  frame.ground_truth = state_.stats.truth_at_or_before(t);
  if (log_.is_open()) {
    log_ << recording::to_json(frame).dump() << '\n';
    ++state_.recorded_frames;
  }
}

void MonitorApp::on_odometry(const msg::Odometry& s) {
  recording::OdometryRecord record{dds::to_seconds(s.stamp()), dds::from_msg(s)};
  std::lock_guard<std::mutex> lock(mutex_);
  count("odometry");
  if (!std::isfinite(record.t) || !record.odometry.is_finite()) {
    ++state_.malformed;
    return;
  }
  state_.odometry.emplace_back(record.t, record.odometry);
  if (log_.is_open()) {
    log_ << recording::to_json(record).dump() << '\n';
    ++state_.recorded_odometry;
  }
}

void MonitorApp::on_estimate(const msg::PoseEstimate& s, const Info& info) {
  const double arrival = dds::now_seconds();
  std::lock_guard<std::mutex> lock(mutex_);
  count("pose_estimate");
  const double gap = state_.last_estimate_arrival > 0.0 ? arrival - state_.last_estimate_arrival : 0.0;
  state_.max_estimate_gap_s = std::max(state_.max_estimate_gap_s, gap);
  state_.last_estimate_arrival = arrival;
  if (state_.source_changes.empty() || state_.source_changes.back().solver != s.solver().to_string())
    state_.source_changes.push_back({arrival, s.solver().to_string(), gap});
  state_.stats.add_solve_time(s.solve_time_us());
  state_.stats.add_estimate_arrival(dds::to_seconds(s.stamp()), arrival);
  state_.stats.add_write(RunStatistics::Stage::kEstimate, dds::to_seconds(s.stamp()), written_at(info));
}

void MonitorApp::on_fused(const msg::FusedState& s, const Info& info) {
  const double arrival = dds::now_seconds();
  const double written = written_at(info);
  std::lock_guard<std::mutex> lock(mutex_);
  count("fused_state");
  const double t = dds::to_seconds(s.stamp());
  const Pose2 pose = dds::from_msg(s.pose());
  if (!state_.stats.add_fused(t, pose, s.localized(), s.last_frame_id(), arrival, written)) {
    ++state_.malformed;
    return;
  }
  if (!state_.fused || state_.fused->localized != s.localized()) state_.localized_change = arrival;
  state_.fused = FusedView{
      t, arrival, pose, dds::covariance_from_msg(s.covariance()), s.localized(), s.last_solver().to_string()};
  state_.fused_error.reset();
  // The truth of this stamp came first (the simulator writes it before the odometry sample).
  if (s.localized())
    if (const std::optional<Pose2> truth = state_.stats.truth_at_or_before(t)) {
      state_.errors.add(arrival, pose, *truth);
      state_.fused_error = pose_error(pose, *truth);
    }
}

void MonitorApp::on_truth(const msg::GroundTruth& s) {
  // With a team, every robot's truth (keyed by robot_id) for its team/pose track's accuracy.
  if (!config_.team.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    team_tracks_.add_truth(s.robot_id().to_string(), dds::to_seconds(s.stamp()), dds::from_msg(s.pose()));
  }
  if (s.robot_id() != config_.robot_id) return;
  std::lock_guard<std::mutex> lock(mutex_);
  count("sim/ground_truth");
  if (!state_.stats.add_truth(dds::to_seconds(s.stamp()), dds::from_msg(s.pose()))) ++state_.malformed;
}

void MonitorApp::on_health(const msg::Health& s) {
  // Every process's health: the processes of a deployment are what the view shows.
  const double stamp = dds::to_seconds(s.stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  count("health");
  if (!std::isfinite(stamp)) {
    ++state_.malformed;
    return;
  }
  auto [it, fresh] = state_.processes.try_emplace(std::string(s.process()));
  ProcessStatus& p = it->second;
  // A restarted process starts its counters again: measure its rates from its new start.
  if (fresh || s.received() < p.received || s.published() < p.published) {
    p.first_stamp = stamp;
    p.first_received = s.received();
    p.first_published = s.published();
    p.first_dropped = s.dropped();
  }
  p.state = s.state();
  p.detail = s.detail();
  p.last_stamp = stamp;
  p.received = s.received();
  p.published = s.published();
  p.dropped = s.dropped();
}

void MonitorApp::on_game_state(const msg::GameState& s) {
  if (!s.heard()) return;  // no GameController yet: nothing of the game to record
  GameStateChange c;
  c.time = dds::now_seconds();
  c.state = dds::to_string(s.state());
  c.phase = dds::to_string(s.phase());
  c.penalty = dds::to_string(s.penalty());
  c.first_half = s.first_half();
  c.penalized = s.penalized();
  c.alive = s.gamecontroller_alive();
  c.own_score = s.own_score();
  c.opponent_score = s.opponent_score();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!state_.game_states.empty() && state_.game_states.back().same_game(c)) return;  // the 1 Hz repeat
  state_.game_states.push_back(c);
}

MonitorSnapshot MonitorApp::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  MonitorSnapshot copy = state_;
  copy.lost = {{"pose_estimate", estimates_.lost()},
               {"fused_state", fused_.lost()},
               {"sim/ground_truth", truth_.lost()},
               {"health", health_.lost()}};
  // The samples still waiting for their truth are matched with what there is (the end of a run).
  TeamTracks tracks = team_tracks_;
  tracks.flush();
  copy.team_robots = tracks.team_robots();
  return copy;
}

MonitorSnapshot MonitorApp::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  MonitorSnapshot copy;
  copy.counts = state_.counts;
  copy.processes = state_.processes;
  copy.source_changes = state_.source_changes;
  copy.last_estimate_arrival = state_.last_estimate_arrival;
  copy.detections_gaps = state_.detections_gaps;
  copy.landmarks_gaps = state_.landmarks_gaps;
  copy.team = state_.team;
  copy.team_members = state_.team_members;
  copy.teammates = state_.teammates;
  copy.fused = state_.fused;
  copy.localized_change = state_.localized_change;
  copy.fused_error = state_.fused_error;
  copy.team_localization = state_.team_localization;
  for (const Teammate& mate : state_.teammates)
    if (const std::optional<Pose2> truth = team_tracks_.truth_near(mate.sample.robot_id, mate.sample.stamp))
      copy.team_errors[mate.sample.robot_id] = pose_error(mate.sample.pose, *truth);
  return copy;
}

void MonitorApp::close_log() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (log_.is_open()) log_.close();
}

}  // namespace ilm
