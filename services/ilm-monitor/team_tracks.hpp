#pragma once
// The whole team as the bench monitor sees it: per robot its ground truth
// (sim/ground_truth, keyed by robot_id), its team/pose track and the accuracy of that track
// against the truth at the nearest stamp, and the age of its newest team/pose at the once-a-second
// snapshots. Pure C++ (core types only); the monitor serializes access with its mutex.
//
// The ages are the monitor's: robots run no teammate reader of their own yet, so "the age of the
// latest teammate pose each robot holds" is measured as what the bench's reader
// (ilm::dds::TeammatePoses, every robot of the team) holds.
//
// Memory is bounded: at most kMaxRobots robots, a kTruthWindowMs window of truth for matching, and
// figure tracks of at most kMaxTrackPoints points (halved, every other point, when full).

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ilm/core/evaluation/accuracy.hpp"
#include "ilm/core/model/pose2.hpp"
#include "ilm/core/team/teammate_table.hpp"

namespace ilm {

/// One robot of the team at the monitor.
struct TeamRobotTrack {
  std::map<std::int64_t, Pose2> truth;  ///< by stamp [ms]: the newest kTruthWindowMs only
  std::vector<Pose2> truth_track;       ///< for the figure: one pose per kTrackStepMs
  std::int64_t last_truth_track_ms = 0;
  std::vector<std::pair<double, Pose2>> team_track;  ///< (stamp [s], pose) of localized team/pose
  std::deque<TeammateSample> pending;                ///< localized team/pose waiting for its truth
  AccuracyStats accuracy;                            ///< team/pose against the truth at its stamp
  unsigned long long poses = 0;                      ///< team/pose samples taken (localized or not)
  unsigned long long unmatched = 0;                  ///< localized ones with no truth within tolerance
  std::optional<TeammateSample> newest;              ///< the newest team/pose seen
  std::optional<double> max_age_s;                   ///< [s] largest age at the snapshots while held
  /// [s] largest age at any poll (every MonitorApp::kTeamPollPeriod): the once-a-second snapshots
  /// alias with the 10 Hz publications (they see about the same phase every time), the polls do not.
  std::optional<double> max_polled_age_s;
  /// The robot's own view (TeamPose.teammates, oldest_teammate_age): the most teammates it held,
  /// and the oldest teammate pose it held [s], over the run.
  int max_teammates_held = 0;
  double max_oldest_teammate_age_s = 0.0;
};

class TeamTracks {
 public:
  static constexpr std::int64_t kMatchToleranceMs = 10;  ///< nearest truth within one 100 Hz step
  static constexpr std::int64_t kTruthWindowMs = 5000;   ///< truth kept for late team/pose samples
  static constexpr std::int64_t kTrackStepMs = 100;      ///< figure's truth track at 10 Hz
  static constexpr std::size_t kMaxTrackPoints = 20000;  ///< per track (over half an hour at 10 Hz)
  static constexpr std::size_t kMaxPending = 200;
  static constexpr std::size_t kMaxRobots = 32;

  /// A ground-truth pose of `robot` at `t` [s]; false when not finite or one robot too many.
  bool add_truth(const std::string& robot, double t, const Pose2& pose);
  /// A team/pose sample; false when it is not newer than the robot's newest (already seen).
  bool add_team_pose(const TeammateSample& sample);
  /// The teammates the reader holds at a snapshot (`snapshot`) or a poll: their ages raise each
  /// robot's max_age_s (snapshots only) and max_polled_age_s (both).
  void note_held(const std::vector<Teammate>& held, bool snapshot);
  /// Matches what is still pending against the truth there is (the end of a run).
  void flush();

  /// `robot`'s truth nearest to `t` [s] within kMatchToleranceMs, if any.
  std::optional<Pose2> truth_near(const std::string& robot, double t) const;

  /// Robots that sent team/pose, by robot_id (ground truth alone does not make a team member).
  std::map<std::string, TeamRobotTrack> team_robots() const;

 private:
  /// Tries to match pending samples of `track`; with `final`, gives up on those without truth.
  static void match(TeamRobotTrack& track, bool final);
  static void add_point(std::vector<Pose2>& track, const Pose2& pose);

  std::map<std::string, TeamRobotTrack> robots_;
};

}  // namespace ilm
