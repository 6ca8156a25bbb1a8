#pragma once
// The DDS side both solver processes share (ilm-solver and ilm-amcl have the same inputs and
// output; README, "Hot swap"): `landmarks` of its robot in, checked here (an unknown enumerator, a
// non-finite stamp, a frame off the timeline: dropped and counted) and handed to the algorithm
// (solver_algorithm.hpp); the latest usable `fused_state` as the algorithm's guess; `pose_estimate`
// out for every frame, at the ownership strength of its rank; `health` on request. On `control`:
// CONTROL_SWAP_SOLVER sets its writer's ownership strength (dds/ownership.hpp), CONTROL_SET_POSE
// and CONTROL_RELOCALIZE go to the algorithm. On `game_state` (ilm-gamecontroller): the core's game
// reactions (ilm/core/game) hold the algorithm while its robot is penalized and carried, and place
// it at the rules' poses when the game says where the robot stands. Without a GameController
// nothing arrives there and nothing changes.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/game/game_placements.hpp"
#include "ilm/core/game/game_reactions.hpp"
#include "ilm/core/tracking/frame_timeline.hpp"
#include "ilm/dds/endpoints.hpp"
#include "ilm/dds/fused_prior.hpp"
#include "ilm/dds/health_reporter.hpp"
#include "ilm/dds/ownership.hpp"
#include "ilm/dds/primary_watch.hpp"
#include "ilm/dds/team.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "solver_algorithm.hpp"

namespace ilm {

/// Who the process is on the wire (its command line; the defaults differ per solver).
struct SolverIdentity {
  std::string robot_id = "robot1";
  std::string solver_name;   ///< the `solver` field of pose_estimate
  std::string process_name;  ///< the `process` field of health
  int strength = 0;          ///< rank of its pose_estimate writer among the solvers (dds/ownership.hpp)
  /// Non-empty: the teammates' team/pose of this team (partition team_<team>) go to the algorithm
  /// before every frame (SolverAlgorithm::set_teammates()); empty: no team reader.
  std::string team;
};

/// The field as the game's placements need it (the field file's dimensions and `placements`).
struct SolverGameSetup {
  FieldDimensions dimensions;
  GamePlacements placements;
};

class SolverNode {
 public:
  /// `algorithm` must outlive the node: the node's readers call it until they are deleted.
  /// `prior_limits`: when a fused state is a guess (TrackerConfig::prior_max_age and the sigmas).
  SolverNode(dds::Participant& participant, SolverAlgorithm& algorithm, const SolverIdentity& identity,
             const TrackerConfig& prior_limits, const SolverGameSetup& game);

  /// Publishes this process's `health` sample (counters since start).
  void publish_health(msg::HealthState state, const std::string& detail);

  unsigned long long frames_solved() const { return health_.published(); }
  /// The ownership strength its pose_estimate writer has now.
  int strength() const;

 private:
  void on_landmarks(const msg::Landmarks& sample);
  void on_fused_state(const msg::FusedState& sample);
  void on_control(const msg::Control& sample);
  void on_game_state(const msg::GameState& sample);
  /// The fused state if it is a guess for the frame stamped t [s] now, else nullptr. With mutex_ held.
  const dds::FusedPrior* usable_prior_at(double t) const;
  /// The primary missed its deadline: a backup publishes its newest estimate again (primary_watch.hpp).
  void on_primary_lost();
  /// After a pose command or a game placement: the fused state is no guess for a while
  /// (kIgnorePriorAfterCommand), and forgotten when the algorithm asks. With mutex_ held.
  void ignore_fused_prior();
  /// Sends `estimate` and keeps it for on_primary_lost(). With mutex_ held.
  void publish(const msg::PoseEstimate& estimate);

  /// [s] after a CONTROL_RELOCALIZE or CONTROL_SET_POSE (or a game placement) the fused state is
  /// no guess for this long: it still holds the pose the operator does not trust.
  static constexpr double kIgnorePriorAfterCommand = 2.0;

  SolverIdentity identity_;
  TrackerConfig prior_limits_;
  SolverGameSetup game_;
  GameReactions reactions_;  // under mutex_
  SolverAlgorithm& algorithm_;
  mutable std::mutex mutex_;              // guards the algorithm and everything below up to the health
  std::optional<dds::FusedPrior> prior_;  ///< the latest usable fused state of this robot
  double ignore_prior_until_ = 0.0;       ///< [s] frame stamps; see kIgnorePriorAfterCommand
  double last_frame_stamp_ = 0.0;         ///< [s] stamp of the last frame taken (for a set pose)
  FrameTimeline timeline_;
  dds::SolverOwnership ownership_;
  std::vector<Observation> observations_;
  dds::LastEstimate last_estimate_;  ///< the newest one sent, for on_primary_lost()
  dds::HealthReporter health_;
  dds::Writer<msg::PoseEstimate, msg::PoseEstimatePubSubType> estimates_;
  dds::OwnershipSwitcher switcher_;           // after the writer it changes: stopped before it is deleted
  std::unique_ptr<dds::TeammatePoses> team_;  ///< with SolverIdentity::team; polled per frame
  // Readers last: they are destroyed first, so no callback runs into a half-destroyed node.
  dds::Reader<msg::FusedState, msg::FusedStatePubSubType> fused_;
  dds::Reader<msg::Landmarks, msg::LandmarksPubSubType> landmarks_;
  dds::Reader<msg::Control, msg::ControlPubSubType> control_;
  dds::Reader<msg::GameState, msg::GameStatePubSubType> game_state_;
  dds::PrimaryWatch watch_;
};

}  // namespace ilm
