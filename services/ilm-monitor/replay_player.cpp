#include "replay_player.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "ilm/dds/cdr.hpp"
#include "ilm/mcap/mcap_reader.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "web_view.hpp"

namespace ilm {
namespace {

constexpr auto kTick = std::chrono::milliseconds(20);

template <class T, class PubSubType>
bool decode_into(const mcap::MessageView& m, double time, std::vector<ReplayPlayer::Timed>& out) {
  T sample;
  if (!dds::decode_cdr<T, PubSubType>(m.data, m.size, sample)) return false;
  out.push_back({time, std::move(sample)});
  return true;
}

}  // namespace

std::string replay_file(const std::string& path) {
  namespace fs = std::filesystem;
  return fs::is_directory(path) ? (fs::path(path) / "run.mcap").string() : path;
}

ReplayPlayer::ReplayPlayer(const std::string& path) : file_(replay_file(path)) {
  if (!std::filesystem::exists(file_))
    throw std::runtime_error(file_ +
                             ": no such recording (give a run folder with run.mcap, or an MCAP file)");
  const mcap::Reader reader(file_);
  for (const mcap::MessageView& m : reader.messages()) {
    const mcap::Channel& channel = reader.channels().at(m.channel_id);
    const double time = static_cast<double>(m.log_time) * 1e-9;
    bool known = true, ok = false;
    const std::string& topic = channel.topic;
    if (topic == "fused_state")
      ok = decode_into<msg::FusedState, msg::FusedStatePubSubType>(m, time, samples_);
    else if (topic == "sim/ground_truth")
      ok = decode_into<msg::GroundTruth, msg::GroundTruthPubSubType>(m, time, samples_);
    else if (topic == "odometry")
      ok = decode_into<msg::Odometry, msg::OdometryPubSubType>(m, time, samples_);
    else if (topic == "landmarks")
      ok = decode_into<msg::Landmarks, msg::LandmarksPubSubType>(m, time, samples_);
    else if (topic == "pose_estimate")
      ok = decode_into<msg::PoseEstimate, msg::PoseEstimatePubSubType>(m, time, samples_);
    else if (topic == "health")
      ok = decode_into<msg::Health, msg::HealthPubSubType>(m, time, samples_);
    else if (topic == "game_state")
      ok = decode_into<msg::GameState, msg::GameStatePubSubType>(m, time, samples_);
    else
      known = false;
    if (known && !ok) ++malformed_;
  }
  if (samples_.empty())
    throw std::runtime_error(file_ +
                             ": nothing to replay (no fused_state, landmarks, ... channel of ilm-monitor's)");
  start_ = samples_.front().time;  // the reader gives log-time order
  end_ = samples_.back().time;
  position_ = start_;
  if (malformed_ > 0) spdlog::warn("{}: {} messages did not decode and are skipped", file_, malformed_);
}

ReplayPlayer::~ReplayPlayer() {
  stop();
}

void ReplayPlayer::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ReplayPlayer::start(WebView& view, bool paused) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (view_) return;
  view_ = &view;
  playing_ = !paused;
  feed_until(position_.load());
  thread_ = std::thread([this] { run(); });
}

void ReplayPlayer::feed_until(double t) {
  for (; next_ < samples_.size() && samples_[next_].time <= t; ++next_)
    std::visit([this](const auto& sample) { view_->take(sample); }, samples_[next_].sample);
  position_ = t;
}

void ReplayPlayer::run() {
  auto last = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, kTick, [this] { return stop_; })) {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - last).count();
    last = now;
    if (!playing_) continue;
    feed_until(std::min(end_, position_.load() + elapsed));
    if (position_ >= end_) playing_ = false;  // at the end: paused there
  }
}

void ReplayPlayer::request(const nlohmann::json& r) {
  if (!r.contains("op") || !r["op"].is_string()) return;
  const std::string op = r["op"];
  std::lock_guard<std::mutex> lock(mutex_);
  if (!view_) return;
  if (op == "play") {
    if (position_ >= end_) {  // from the start again
      view_->clear();
      next_ = 0;
      feed_until(start_);
    }
    playing_ = true;
  } else if (op == "pause") {
    playing_ = false;
  } else if (op == "seek" && r.contains("time") && r["time"].is_number()) {
    const double t = r["time"].get<double>();
    if (!(t >= start_ && t <= end_)) return;
    if (t < position_) {  // back: the view again from the start, as it was at t
      view_->clear();
      next_ = 0;
    }
    feed_until(t);
  }
}

nlohmann::json ReplayPlayer::status() const {
  return {{"start", start_},
          {"end", end_},
          {"time", position_.load()},
          {"playing", playing_.load()},
          {"file", file_}};
}

double ReplayPlayer::time() const {
  return position_;
}

}  // namespace ilm
