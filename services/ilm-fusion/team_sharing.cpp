#include "team_sharing.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

namespace ilm {

TeamSharing::TeamSharing(dds::Participant& participant, const std::string& team, const std::string& robot_id,
                         double rate_hz, std::function<std::optional<TeamPoseState>()> state)
    : publisher_(participant, team, robot_id),
      view_(participant, team, robot_id),
      period_(std::chrono::nanoseconds(static_cast<long long>(1e9 / rate_hz))),
      state_(std::move(state)),
      thread_([this] { run(); }) {}

TeamSharing::~TeamSharing() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

std::vector<Teammate> TeamSharing::teammates() {
  return view_.latest();
}

unsigned long long TeamSharing::published() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

void TeamSharing::run() {
  // On a fixed grid (not period after each write), so the rate does not drift with the work.
  auto next = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    lock.unlock();
    dds::TeamView view;
    for (const Teammate& mate : view_.latest()) {
      ++view.teammates;
      view.oldest_age = std::max(view.oldest_age, mate.age);
    }
    if (const std::optional<TeamPoseState> s = state_())
      if (publisher_.publish(s->stamp, s->pose, s->covariance, s->localized, s->active_solver, view)) {
        lock.lock();
        ++published_;
        lock.unlock();
      }
    next += period_;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;  // fell behind (a stalled machine): no burst to catch up
    lock.lock();
    wake_.wait_until(lock, next, [this] { return stop_; });
  }
}

}  // namespace ilm
