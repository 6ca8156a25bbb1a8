#include "web_view.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "dead_reckoning.hpp"
#include "ilm/dds/convert.hpp"
#include "ilm/dds/game_state.hpp"
#include "ilm/web/embedded_files.hpp"
#include "report.hpp"

namespace ilm {
namespace {

constexpr double kTruthKeep = 2.0;      // [s] of ground truth kept to find the one at a fused stamp
constexpr std::size_t kFramesKept = 8;  // frames waiting for their estimate

nlohmann::json pose_json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}};
}

std::map<std::string, web::StaticFile> page_files() {
  std::map<std::string, web::StaticFile> files;
  for (const auto& [name, body] : web::embedded_files()) {
    const bool html = name.size() > 5 && name.compare(name.size() - 5, 5, ".html") == 0;
    const bool js = name.size() > 3 && name.compare(name.size() - 3, 3, ".js") == 0;
    const std::string type = html ? "text/html; charset=utf-8"
                             : js ? "text/javascript; charset=utf-8"
                                  : "text/css; charset=utf-8";
    files["/" + name] = {type, body};
    if (name == "index.html") files["/"] = {type, body};
  }
  return files;
}

const char* status_name(msg::PoseStatus s) {
  switch (s) {
    case msg::POSE_OK:
      return "ok";
    case msg::POSE_TOO_FEW_LANDMARKS:
      return "too_few_landmarks";
    case msg::POSE_INVALID_INPUT:
      return "invalid_input";
    case msg::POSE_TOO_MANY_LANDMARKS:
      return "too_many_landmarks";
    case msg::POSE_DEGENERATE_GEOMETRY:
      return "degenerate_geometry";
    case msg::POSE_HIGH_ERROR:
      return "high_error";
    case msg::POSE_AMBIGUOUS:
      return "ambiguous";
    case msg::POSE_NOT_LOCALIZED:
      return "not_localized";
  }
  return "unknown";
}

}  // namespace

std::string field_message(const FieldMap& map) {
  const FieldDimensions& d = map.dimensions();
  nlohmann::json landmarks = nlohmann::json::array();
  for (const Landmark& l : map.landmarks())
    landmarks.push_back(
        {{"type", std::string(to_string(l.type))}, {"x", l.p_world.x()}, {"y", l.p_world.y()}});
  return nlohmann::json{{"type", "field"},
                        {"dimensions",
                         {{"field_length", d.field_length},
                          {"field_width", d.field_width},
                          {"goal_width", d.goal_width},
                          {"goal_area_length", d.goal_area_length},
                          {"goal_area_width", d.goal_area_width},
                          {"penalty_mark_distance", d.penalty_mark_distance},
                          {"centre_circle_diameter", d.centre_circle_diameter},
                          {"penalty_area_length", d.penalty_area_length},
                          {"penalty_area_width", d.penalty_area_width}}},
                        {"landmarks", landmarks}}
      .dump();
}

WebView::WebView(dds::Participant* participant, const FieldMap& map, WebViewConfig config)
    : map_(map), config_(std::move(config)), field_json_(field_message(map_)), solver_(map_, IlmConfig{}) {
  if (participant && !config_.team.empty())
    team_ = std::make_unique<dds::TeammatePoses>(*participant, config_.team, "");
  const auto where = [](const web::HttpAddress& a) { return a.host + ":" + std::to_string(a.port); };
  if (config_.page) try {
      web::WebSocketEndpoint live;
      live.on_open = [this](web::ClientId) { return std::vector<std::string>{field_json_, state_message()}; };
      live.on_text = [this](web::ClientId, const std::string& text) {
        // The page's replay requests; anything else (or anything live) is ignored.
        const nlohmann::json request = nlohmann::json::parse(text, nullptr, false);
        if (config_.on_request && request.is_object()) config_.on_request(request);
      };
      server_ = std::make_unique<web::WebServer>(*config_.page, page_files(), live);
      spdlog::info("live view on http://{}:{}/", config_.page->host, server_->port());
    } catch (const std::runtime_error& e) {
      spdlog::warn("no live view on {}: {}", where(*config_.page), e.what());
    }
  if (config_.foxglove) try {
      const std::string field = foxglove::field_scene(map_);
      foxglove_ = std::make_unique<web::FoxgloveServer>(
          *config_.foxglove, "ilm-monitor " + config_.robot_id, foxglove::channels(),
          [field](std::uint32_t channel) { return channel == foxglove::kField ? field : std::string(); });
      spdlog::info("Foxglove WebSocket on ws://{}:{}", config_.foxglove->host, foxglove_->port());
    } catch (const std::runtime_error& e) {
      spdlog::warn("no Foxglove WebSocket on {}: {}", where(*config_.foxglove), e.what());
    }
  if (participant) {
    dds::Participant& p = *participant;
    const dds::ReaderOptions mine = dds::for_robot(config_.robot_id);
    fused_reader_.emplace(
        p, "fused_state", [this](const msg::FusedState& s, const auto&) { take(s); },
        dds::newest_of_robot("fused_state_latest", config_.robot_id));
    truth_reader_.emplace(
        p, "sim/ground_truth", [this](const msg::GroundTruth& s, const auto&) { take(s); }, mine);
    odometry_reader_.emplace(
        p, "odometry", [this](const msg::Odometry& s, const auto&) { take(s); }, mine);
    landmarks_reader_.emplace(
        p, "landmarks", [this](const msg::Landmarks& s, const auto&) { take(s); }, mine);
    estimate_reader_.emplace(
        p, "pose_estimate", [this](const msg::PoseEstimate& s, const auto&) { take(s); }, mine);
    health_reader_.emplace(
        p, "health", [this](const msg::Health& s, const auto&) { take(s); }, dds::ReaderOptions{});
    game_reader_.emplace(
        p, "game_state", [this](const msg::GameState& s, const auto&) { take(s); }, mine);
  }
  pusher_ = std::thread([this] { push_loop(); });
}

void WebView::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  fused_.reset();
  truths_.clear();
  odometry_pose_.reset();
  odometry_stamp_ = 0.0;
  frames_.clear();
  estimate_.reset();
  estimate_frame_.reset();
  processes_.clear();
  game_.reset();
  events_.clear();
  foxglove_fused_stamp_ = -1.0;
  foxglove_frame_ = 0;
}

WebView::~WebView() {
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  pusher_.join();
  server_.reset();
  foxglove_.reset();
}

void WebView::push_loop() {
  const auto period = std::chrono::duration<double>(1.0 / config_.update_rate);
  std::unique_lock<std::mutex> lock(wake_mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stop_; })) {
    lock.unlock();
    if (server_ && server_->clients() > 0) server_->broadcast(state_message());  // else nobody watches
    if (foxglove_) publish_foxglove();
    lock.lock();
  }
}

void WebView::add_event(const std::string& kind, const std::string& text) {
  events_.push_back({now(), kind, text});
  while (events_.size() > config_.max_events) events_.pop_front();
}

void WebView::take(const msg::FusedState& s) {
  if (s.robot_id() != config_.robot_id) return;      // a teammate's
  if (!dds::from_msg(s.pose()).is_finite()) return;  // malformed: the report counts it
  std::lock_guard<std::mutex> lock(mutex_);
  if (fused_) {
    if (fused_->localized() && !s.localized()) add_event("lost", "not localized");
    if (!fused_->localized() && s.localized())
      add_event("localized", "localized by " + s.last_solver().to_string());
    if (s.localized() && !fused_->last_solver().to_string().empty() &&
        s.last_solver() != fused_->last_solver())
      add_event("solver",
                "solver " + fused_->last_solver().to_string() + " -> " + s.last_solver().to_string());
  }
  fused_ = s;
  if (!odometry_pose_ && s.localized()) {
    odometry_pose_ = dds::from_msg(s.pose());  // without a truth: from the first fused pose
    odometry_stamp_ = dds::to_seconds(s.stamp());
  }
}

void WebView::take(const msg::GroundTruth& s) {
  if (s.robot_id() != config_.robot_id) return;  // a teammate's
  if (!dds::from_msg(s.pose()).is_finite()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  truths_.push_back(s);
  const double newest = dds::to_seconds(s.stamp());
  while (!truths_.empty() && dds::to_seconds(truths_.front().stamp()) < newest - kTruthKeep)
    truths_.pop_front();
  if (!odometry_pose_) {
    odometry_pose_ = dds::from_msg(s.pose());
    odometry_stamp_ = newest;
  }
}

void WebView::take(const msg::Odometry& s) {
  if (s.robot_id() != config_.robot_id) return;  // a teammate's
  const Odometry u{s.v_forward(), s.v_side(), s.yaw_rate()};
  const double t = dds::to_seconds(s.stamp());
  if (!u.is_finite() || !std::isfinite(t)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!odometry_pose_) return;
  const double dt = t - odometry_stamp_;
  dead_reckon(*odometry_pose_, u, dt);
  if (dt > 0.0 || dt < -1.0) odometry_stamp_ = t;
}

void WebView::take(const msg::Landmarks& s) {
  if (s.robot_id() != config_.robot_id) return;  // a teammate's
  std::lock_guard<std::mutex> lock(mutex_);
  frames_[s.frame_id()] = s;
  while (frames_.size() > kFramesKept) frames_.erase(frames_.begin());
}

void WebView::take(const msg::PoseEstimate& s) {
  if (s.robot_id() != config_.robot_id) return;  // a teammate's
  std::lock_guard<std::mutex> lock(mutex_);
  if (s.relocalized() && s.status() == msg::POSE_OK)
    add_event("relocalized", "relocalized by " + s.solver().to_string());
  const auto frame = frames_.find(s.frame_id());
  if (frame == frames_.end()) return;  // its landmarks lost on the way here: keep the last one
  estimate_ = s;
  estimate_frame_ = frame->second;
  frames_.erase(frames_.begin(), std::next(frame));
}

void WebView::take(const msg::Health& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = processes_.find(s.process().to_string());
  if (it != processes_.end() && it->second.state() != s.state() && s.state() != msg::HEALTH_OK)
    add_event("health",
              s.process().to_string() + " " + state_name(s.state()) + ": " + s.detail().to_string());
  processes_[s.process().to_string()] = s;
}

void WebView::take(const msg::GameState& s) {
  if (s.robot_id() != config_.robot_id) return;  // a teammate's
  std::lock_guard<std::mutex> lock(mutex_);
  if (!game_ || game_->penalized() != s.penalized())
    add_event(s.penalized() ? "penalized" : "unpenalized",
              s.penalized() ? std::string("penalized: ") + dds::to_string(s.penalty()) : "unpenalized");
  game_ = s;
}

std::optional<WebView::FrameView> WebView::frame_view() {
  if (!estimate_ || !estimate_frame_) return std::nullopt;
  FrameView view;
  view.id = estimate_->frame_id();
  view.status = status_name(estimate_->status());
  view.solver = estimate_->solver().to_string();
  view.stamp = dds::to_seconds(estimate_->stamp());
  std::vector<Observation> observations;
  const Pose2 estimate = dds::from_msg(estimate_->pose());
  if (!dds::from_msg(*estimate_frame_, observations) || estimate_->status() != msg::POSE_OK ||
      !estimate.is_finite())
    return view;
  view.estimate = estimate;
  // The matching, re-derived (see web_view.hpp): ILM from the frame's own estimate.
  const SolveResult again = solver_.solve(observations, estimate);
  std::vector<int> matched(observations.size(), -1);
  if (again.ok())
    for (const Match& m : again.matches) matched[static_cast<std::size_t>(m.observation)] = m.landmark;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const Eigen::Vector2d p = estimate.transform(observations[i].p_body);
    foxglove::PlacedDetection d{std::string(to_string(observations[i].type)), p.x(), p.y(), false, 0.0, 0.0};
    if (matched[i] >= 0) {
      const Eigen::Vector2d l = map_.landmarks()[static_cast<std::size_t>(matched[i])].p_world;
      d.matched = true;
      d.landmark_x = l.x();
      d.landmark_y = l.y();
    }
    view.detections.push_back(d);
  }
  return view;
}

void WebView::publish_foxglove() {
  const auto ns = [](double seconds) {
    return static_cast<std::uint64_t>(std::llround(std::max(0.0, seconds) * 1e9));
  };
  std::vector<std::pair<std::uint32_t, std::pair<double, std::string>>> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fused_ && fused_->localized() && dds::to_seconds(fused_->stamp()) != foxglove_fused_stamp_) {
      const double stamp = dds::to_seconds(fused_->stamp());
      foxglove_fused_stamp_ = stamp;
      if (foxglove_->subscribed(foxglove::kPose))
        out.push_back(
            {foxglove::kPose, {stamp, foxglove::pose_in_frame(dds::from_msg(fused_->pose()), stamp)}});
      if (odometry_pose_ && foxglove_->subscribed(foxglove::kOdometry))
        out.push_back({foxglove::kOdometry, {stamp, foxglove::pose_in_frame(*odometry_pose_, stamp)}});
      for (const msg::GroundTruth& g : truths_)
        if (std::abs(dds::to_seconds(g.stamp()) - stamp) < 1e-6 && foxglove_->subscribed(foxglove::kTruth))
          out.push_back({foxglove::kTruth, {stamp, foxglove::pose_in_frame(dds::from_msg(g.pose()), stamp)}});
    }
    if (estimate_ && estimate_->frame_id() != foxglove_frame_ &&
        foxglove_->subscribed(foxglove::kDetections)) {
      foxglove_frame_ = estimate_->frame_id();
      if (const std::optional<FrameView> view = frame_view())
        out.push_back({foxglove::kDetections,
                       {view->stamp, foxglove::detections_scene(view->detections, view->stamp)}});
    }
  }
  if (foxglove_->subscribed(foxglove::kState)) out.push_back({foxglove::kState, {now(), state_message()}});
  for (const auto& [channel, message] : out) foxglove_->publish(channel, ns(message.first), message.second);
}

std::string WebView::state_message() {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json robot{{"id", config_.robot_id}};
  robot["localized"] = fused_ && fused_->localized();
  if (fused_) {
    const Pose2 pose = dds::from_msg(fused_->pose());
    const Eigen::Matrix3d c = dds::covariance_from_msg(fused_->covariance());
    robot["stamp"] = dds::to_seconds(fused_->stamp());
    robot["pose"] = pose_json(pose);
    robot["covariance"] = {c(0, 0), c(0, 1), c(0, 2), c(1, 0), c(1, 1), c(1, 2), c(2, 0), c(2, 1), c(2, 2)};
    robot["solver"] = fused_->last_solver().to_string();
    // The truth at the fused state's stamp (both at the odometry's ticks in simulation).
    const double stamp = dds::to_seconds(fused_->stamp());
    const msg::GroundTruth* nearest = nullptr;
    for (const msg::GroundTruth& g : truths_)
      if (!nearest ||
          std::abs(dds::to_seconds(g.stamp()) - stamp) < std::abs(dds::to_seconds(nearest->stamp()) - stamp))
        nearest = &g;
    if (nearest && std::abs(dds::to_seconds(nearest->stamp()) - stamp) < 0.05) {
      const Pose2 truth = dds::from_msg(nearest->pose());
      robot["truth"] = pose_json(truth);
      robot["error"] = {{"position", position_distance(pose, truth)},
                        {"heading_deg", heading_distance(pose, truth) * 180.0 / M_PI}};
    }
  }
  if (odometry_pose_) robot["odometry"] = pose_json(*odometry_pose_);
  if (game_) robot["penalized"] = game_->penalized();
  if (const std::optional<FrameView> view = frame_view()) {
    nlohmann::json frame{{"id", view->id}, {"status", view->status}, {"solver", view->solver}};
    if (view->estimate) frame["estimate"] = pose_json(*view->estimate);
    nlohmann::json detections = nlohmann::json::array();
    for (const foxglove::PlacedDetection& d : view->detections) {
      nlohmann::json j{{"type", d.type}, {"x", d.x}, {"y", d.y}};
      if (d.matched) j["matched"] = {{"x", d.landmark_x}, {"y", d.landmark_y}};
      detections.push_back(j);
    }
    frame["detections"] = detections;
    robot["frame"] = frame;
  }
  nlohmann::json processes = nlohmann::json::array();
  for (const auto& [name, h] : processes_)
    processes.push_back({{"name", name},
                         {"state", state_name(h.state())},
                         {"detail", h.detail().to_string()},
                         {"age", now() - dds::to_seconds(h.stamp())}});  // health comes once a second
  nlohmann::json teammates = nlohmann::json::array();
  if (team_)
    for (const Teammate& mate : team_->latest())
      teammates.push_back({{"id", mate.sample.robot_id},
                           {"pose", pose_json(mate.sample.pose)},
                           {"localized", mate.sample.localized},
                           {"quality", mate.sample.quality},
                           {"age", mate.age}});
  nlohmann::json events = nlohmann::json::array();
  for (const Event& e : events_) events.push_back({{"time", e.time}, {"kind", e.kind}, {"text", e.text}});
  nlohmann::json state{{"type", "state"},        {"time", now()},          {"robots", {robot}},
                       {"teammates", teammates}, {"processes", processes}, {"events", events}};
  if (config_.replay_status) state["replay"] = config_.replay_status();
  return state.dump();
}

}  // namespace ilm
