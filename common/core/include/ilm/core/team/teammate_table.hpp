#pragma once
// The teammates a robot knows about (team sharing, docs/team-and-security.md): the newest
// `team/pose` of each other robot of the team, with its age, and the quality figure a robot
// publishes with its own pose. Pure logic, no DDS and no clock: the caller passes the time, so that
// the unit tests can check the age and drop rules without timing (ilm::dds::TeammatePoses is the
// DDS side).

#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "ilm/core/model/pose2.hpp"

namespace ilm {

/// One robot's shared localization, as received (the fields of the IDL's TeamPose).
struct TeammateSample {
  std::string robot_id;
  std::string team;
  double stamp = 0.0;  ///< [s] time of the fused state (same clock as the `now` passed below)
  Pose2 pose;          ///< T_world_body
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, theta)
  double quality = 0.0;                                  ///< (0, 1]; 0 when not localized
  bool localized = false;
  std::string active_solver;  ///< solver of the last applied estimate, "" before the first
  /// This robot's own view of its team when it sent the sample: how many teammates' poses it
  /// held, and the age of the oldest [s] (0 when none), so that the bench sees every robot's view.
  int teammates = 0;
  double oldest_teammate_age = 0.0;
};

/// A teammate as a consumer sees it: its newest sample and how old that is.
struct Teammate {
  TeammateSample sample;
  double age = 0.0;  ///< [s] now - sample.stamp, >= 0
};

struct TeammateTableConfig {
  /// [s] a teammate whose newest sample is older than this is not reported (and forgotten): the
  /// topic's lifespan (0.5 s, config/dds/topics.xml) drops it on the DDS side, this guards on the
  /// stamp (a writer with a stale clock or a stuck fusion).
  double max_age = 0.5;
  /// [s] a stamp up to this far in the future is taken as age 0 (clocks of two machines); further
  /// ahead it is a broken stamp, and the sample is dropped as malformed.
  double max_future = 0.5;
};

/// Why a sample was not taken (counted per reason).
enum class TeammateOffer { Taken, Own, OtherTeam, Malformed, Stale, Older };

/// Newest sample per robot of one team, excluding the own robot. Not thread-safe: the DDS side
/// holds a mutex around it.
class TeammateTable {
 public:
  TeammateTable(std::string team, std::string own_robot_id, TeammateTableConfig config = {});

  /// Takes `sample` as its robot's newest, unless it is the own robot's, of another team,
  /// malformed (empty robot_id, non-finite pose, stamp or covariance, quality outside [0, 1],
  /// stamp further than max_future ahead of `now`), already older than max_age, or older than the
  /// sample held for that robot (reordered).
  TeammateOffer offer(const TeammateSample& sample, double now);

  /// Every teammate whose newest sample is at most max_age old at `now`, by robot_id; older ones
  /// are forgotten.
  std::vector<Teammate> latest(double now);

  std::size_t count(TeammateOffer reason) const;
  const std::string& team() const { return team_; }
  const std::string& own_robot_id() const { return own_; }
  const TeammateTableConfig& config() const { return config_; }

 private:
  std::string team_, own_;
  TeammateTableConfig config_;
  std::map<std::string, TeammateSample> newest_;
  std::map<TeammateOffer, std::size_t> counts_;
};

/// The `quality` a robot publishes: 0 when not localized or when the covariance is not finite,
/// else 1 / (1 + (sigma_xy / 0.3 m)^2 + (sigma_theta / 0.3 rad)^2) in (0, 1], with sigma_xy the
/// RMS of the x and y standard deviations: about 0.9 for a tracked robot (0.1 m, 2 degrees), 0.5
/// at 0.3 m, near 0 for a robot that has just resumed with a grown covariance.
double team_pose_quality(const Eigen::Matrix3d& covariance, bool localized);

/// A team name usable as a DDS partition ("team_<team>"): 1 to 32 characters of A-Z a-z 0-9 _ -
/// (no partition wildcards such as * or ?, which would match other teams' partitions).
bool valid_team_name(const std::string& team);

}  // namespace ilm
