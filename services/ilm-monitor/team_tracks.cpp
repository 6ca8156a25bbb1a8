#include "team_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "ilm/core/evaluation/run_statistics.hpp"

namespace ilm {
namespace {

/// The truth nearest to `ms` within the tolerance, if any.
std::optional<Pose2> nearest_truth(const std::map<std::int64_t, Pose2>& truth, std::int64_t ms) {
  const auto after = truth.lower_bound(ms);
  std::optional<std::pair<std::int64_t, Pose2>> best;
  const auto consider = [&](std::map<std::int64_t, Pose2>::const_iterator it) {
    const std::int64_t d = std::llabs(it->first - ms);
    if (d <= TeamTracks::kMatchToleranceMs && (!best || d < best->first)) best = {{d, it->second}};
  };
  if (after != truth.end()) consider(after);
  if (after != truth.begin()) consider(std::prev(after));
  if (!best) return std::nullopt;
  return best->second;
}

}  // namespace

bool TeamTracks::add_truth(const std::string& robot, double t, const Pose2& pose) {
  if (!std::isfinite(t) || !is_finite(pose)) return false;
  if (!robots_.count(robot) && robots_.size() >= kMaxRobots) return false;
  TeamRobotTrack& track = robots_[robot];
  const std::int64_t ms = RunStatistics::to_ms(t);
  track.truth[ms] = pose;
  // A restarted simulator starts again from older stamps: the window follows the newest.
  const std::int64_t newest = track.truth.rbegin()->first;
  track.truth.erase(track.truth.begin(), track.truth.lower_bound(newest - kTruthWindowMs));
  if (track.truth_track.empty() || std::llabs(ms - track.last_truth_track_ms) >= kTrackStepMs) {
    add_point(track.truth_track, pose);
    track.last_truth_track_ms = ms;
  }
  match(track, false);
  return true;
}

std::optional<Pose2> TeamTracks::truth_near(const std::string& robot, double t) const {
  const auto it = robots_.find(robot);
  if (it == robots_.end() || !std::isfinite(t)) return std::nullopt;
  return nearest_truth(it->second.truth, RunStatistics::to_ms(t));
}

bool TeamTracks::add_team_pose(const TeammateSample& sample) {
  if (!robots_.count(sample.robot_id) && robots_.size() >= kMaxRobots) return false;
  TeamRobotTrack& track = robots_[sample.robot_id];
  if (track.newest && sample.stamp <= track.newest->stamp) return false;
  track.newest = sample;
  ++track.poses;
  // The robot's own view of its team, as its fusion reports it in every team/pose.
  track.max_teammates_held = std::max(track.max_teammates_held, sample.teammates);
  track.max_oldest_teammate_age_s = std::max(track.max_oldest_teammate_age_s, sample.oldest_teammate_age);
  if (!sample.localized) return true;  // its pose means nothing before the first estimate
  track.team_track.emplace_back(sample.stamp, sample.pose);
  if (track.team_track.size() > kMaxTrackPoints) {
    std::vector<std::pair<double, Pose2>> half;
    for (std::size_t i = 0; i < track.team_track.size(); i += 2) half.push_back(track.team_track[i]);
    track.team_track = std::move(half);
  }
  track.pending.push_back(sample);
  if (track.pending.size() > kMaxPending) {
    track.pending.pop_front();
    ++track.unmatched;
  }
  match(track, false);
  return true;
}

void TeamTracks::note_held(const std::vector<Teammate>& held, bool snapshot) {
  const auto raise = [](std::optional<double>& max_age, double age) {
    max_age = std::max(max_age.value_or(0.0), age);
  };
  for (const Teammate& mate : held) {
    auto it = robots_.find(mate.sample.robot_id);
    if (it == robots_.end()) continue;  // not taken by add_team_pose (one robot too many)
    raise(it->second.max_polled_age_s, mate.age);
    if (snapshot) raise(it->second.max_age_s, mate.age);
  }
}

void TeamTracks::flush() {
  for (auto& [robot, track] : robots_) match(track, true);
}

std::map<std::string, TeamRobotTrack> TeamTracks::team_robots() const {
  std::map<std::string, TeamRobotTrack> out;
  for (const auto& [robot, track] : robots_)
    if (track.poses > 0) {
      TeamRobotTrack copy = track;
      copy.truth.clear();  // the matching window: not needed by the report or the figure
      copy.pending.clear();
      out.emplace(robot, std::move(copy));
    }
  return out;
}

void TeamTracks::match(TeamRobotTrack& track, bool final) {
  while (!track.pending.empty()) {
    const TeammateSample& sample = track.pending.front();
    const std::int64_t ms = RunStatistics::to_ms(sample.stamp);
    // The truth at that stamp can still come (two topics, two paths) until a newer one is in.
    const bool complete = !track.truth.empty() && track.truth.rbegin()->first >= ms + kMatchToleranceMs;
    const auto exact = track.truth.find(ms);
    if (exact == track.truth.end() && !complete && !final) return;
    if (const auto truth =
            exact != track.truth.end() ? std::optional<Pose2>(exact->second) : nearest_truth(track.truth, ms))
      track.accuracy.add(sample.pose, *truth);
    else
      ++track.unmatched;
    track.pending.pop_front();
  }
}

void TeamTracks::add_point(std::vector<Pose2>& track, const Pose2& pose) {
  track.push_back(pose);
  if (track.size() <= kMaxTrackPoints) return;
  std::vector<Pose2> half;
  half.reserve(track.size() / 2 + 1);
  for (std::size_t i = 0; i < track.size(); i += 2) half.push_back(track[i]);
  track = std::move(half);
}

}  // namespace ilm
