#pragma once
// Team sharing: `team/pose` out of each robot's fusion, and the teammates' poses
// in, for any consumer (a behaviour process, the bench monitor).
//
// Both sides live in the DDS partition "team_<team>" (team_partition()), on a Publisher or
// Subscriber of their own: the Participant's default ones have no partition, and the permissions
// that deploy/security/make-certs.sh writes grant team/pose only in that partition. Two teams on
// one domain therefore never match each other's endpoints. QoS: profile "team/pose" of
// config/dds/topics.xml (best effort, keep last 1 per robot, lifespan 0.5 s).
//
// Both objects must be destroyed before their Participant (they delete their own entities).
//
//   ilm::dds::TeammatePoses team(participant, "team1", "robot1");
//   for (const ilm::Teammate& mate : team.latest())   // robot2, robot3, ... never robot1
//     use(mate.sample.robot_id, mate.sample.pose, mate.sample.quality, mate.age);

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/team/teammate_table.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/participant_entity.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

/// The topic and the profile name of config/dds/topics.xml.
inline constexpr const char* kTeamPoseTopic = "team/pose";

/// "team_<team>"; throws std::invalid_argument for a team name valid_team_name() refuses.
std::string team_partition(const std::string& team);

msg::TeamPose to_msg(const TeammateSample& sample);
TeammateSample from_msg(const msg::TeamPose& sample);

/// What a robot itself holds of its team when it publishes (TeamPose.teammates and
/// oldest_teammate_age).
struct TeamView {
  int teammates = 0;
  double oldest_age = 0.0;  ///< [s]
};

/// Writes this robot's `team/pose` in its team's partition.
class TeamPosePublisher {
 public:
  /// Throws std::invalid_argument for a bad team name or an empty robot_id, std::runtime_error
  /// when an entity cannot be created (the profile missing).
  TeamPosePublisher(Participant& participant, const std::string& team, const std::string& robot_id);
  ~TeamPosePublisher();
  TeamPosePublisher(const TeamPosePublisher&) = delete;
  TeamPosePublisher& operator=(const TeamPosePublisher&) = delete;

  /// Publishes the robot's state at `stamp` [s]; quality is team_pose_quality(covariance, localized).
  bool publish(double stamp, const Pose2& pose, const Eigen::Matrix3d& covariance, bool localized,
               const std::string& active_solver, const TeamView& view = {});
  /// Publishes `sample` as it is (robot_id and team included: tests write other robots' samples).
  bool write(const msg::TeamPose& sample);
  int matched() const;
  const std::string& team() const { return team_; }

 private:
  std::string team_, robot_id_;
  std::optional<WriterEntity> writer_;  ///< on a publisher of the team's partition
};

/// Reads `team/pose` of one team: the newest pose of every teammate (the own robot excluded), at
/// most `config.max_age` old. Thread-safe; samples arrive on a Fast DDS thread.
class TeammatePoses {
 public:
  struct Counts {
    std::size_t received = 0;    ///< valid samples taken from DDS
    std::size_t taken = 0;       ///< held as a teammate's newest
    std::size_t own = 0;         ///< of `own_robot_id` (ignored, not an error)
    std::size_t malformed = 0;   ///< empty robot_id, non-finite values, quality out of range, stamp ahead
    std::size_t other_team = 0;  ///< team field not this team (cannot come through the partition)
    std::size_t stale = 0;       ///< older than max_age on arrival
    std::size_t older = 0;       ///< older than the one already held for that robot
  };

  /// `own_robot_id` empty: every robot of the team (a bench monitor). Throws as TeamPosePublisher.
  TeammatePoses(Participant& participant, const std::string& team, const std::string& own_robot_id,
                TeammateTableConfig config = {});
  ~TeammatePoses();
  TeammatePoses(const TeammatePoses&) = delete;
  TeammatePoses& operator=(const TeammatePoses&) = delete;

  /// Every teammate heard from within max_age of `now` [s, system clock: now_seconds()], with
  /// its age; sorted by robot_id.
  std::vector<Teammate> latest(double now);
  std::vector<Teammate> latest();  ///< at now_seconds()

  Counts counts() const;
  int matched() const;  ///< team/pose writers matched (in this team's partition)
  const std::string& team() const { return team_; }

 private:
  class Listener : public fdds::DataReaderListener {
   public:
    explicit Listener(TeammatePoses& owner) : owner_(owner) {}
    void on_data_available(fdds::DataReader* reader) override;

   private:
    TeammatePoses& owner_;
  };

  std::string team_;
  mutable std::mutex mutex_;  // guards table_ and counts_
  TeammateTable table_;
  std::size_t received_ = 0;
  Listener listener_{*this};
  std::optional<ReaderEntity> reader_;  ///< on a subscriber of the team's partition; deleted first
};

}  // namespace ilm::dds
