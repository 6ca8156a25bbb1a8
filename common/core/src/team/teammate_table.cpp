#include "ilm/core/team/teammate_table.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ilm {
namespace {

constexpr std::size_t kMaxNameLength = 32;  // string<32> in idl/ilm_msgs.idl

bool malformed(const TeammateSample& s, double now, double max_future) {
  return s.robot_id.empty() || !s.pose.is_finite() || !std::isfinite(s.stamp) || !s.covariance.allFinite() ||
         !(s.quality >= 0.0 && s.quality <= 1.0) || !(s.stamp - now <= max_future) || s.teammates < 0 ||
         !(s.oldest_teammate_age >= 0.0 && std::isfinite(s.oldest_teammate_age));
}

}  // namespace

TeammateTable::TeammateTable(std::string team, std::string own_robot_id, TeammateTableConfig config)
    : team_(std::move(team)), own_(std::move(own_robot_id)), config_(config) {}

TeammateOffer TeammateTable::offer(const TeammateSample& sample, double now) {
  TeammateOffer result = TeammateOffer::Taken;
  if (malformed(sample, now, config_.max_future)) {
    result = TeammateOffer::Malformed;
  } else if (sample.robot_id == own_) {
    result = TeammateOffer::Own;
  } else if (sample.team != team_) {
    result = TeammateOffer::OtherTeam;
  } else if (now - sample.stamp > config_.max_age) {
    result = TeammateOffer::Stale;
  } else if (const auto it = newest_.find(sample.robot_id);
             it != newest_.end() && sample.stamp < it->second.stamp) {
    result = TeammateOffer::Older;
  } else {
    newest_[sample.robot_id] = sample;
  }
  ++counts_[result];
  return result;
}

std::vector<Teammate> TeammateTable::latest(double now) {
  std::vector<Teammate> out;
  for (auto it = newest_.begin(); it != newest_.end();) {
    const double age = now - it->second.stamp;
    if (age > config_.max_age) {
      it = newest_.erase(it);
      continue;
    }
    out.push_back({it->second, std::max(age, 0.0)});
    ++it;
  }
  return out;
}

std::size_t TeammateTable::count(TeammateOffer reason) const {
  const auto it = counts_.find(reason);
  return it == counts_.end() ? 0 : it->second;
}

double team_pose_quality(const Eigen::Matrix3d& covariance, bool localized) {
  if (!localized || !covariance.allFinite()) return 0.0;
  const double var_xy = std::max(0.5 * (covariance(0, 0) + covariance(1, 1)), 0.0);  // [m^2]
  const double var_theta = std::max(covariance(2, 2), 0.0);                          // [rad^2]
  constexpr double kSigmaRef = 0.3;  // [m] and [rad]: quality 0.5 at this sigma alone
  return 1.0 / (1.0 + var_xy / (kSigmaRef * kSigmaRef) + var_theta / (kSigmaRef * kSigmaRef));
}

bool valid_team_name(const std::string& team) {
  if (team.empty() || team.size() > kMaxNameLength) return false;
  return std::all_of(team.begin(), team.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

}  // namespace ilm
