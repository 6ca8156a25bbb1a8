#pragma once
// The true motion of a robot in a scripted game (ilm/config/game_script.hpp): the trajectory,
// interrupted by what the referees and the game do to it.
//  - Penalized (other than motion in SET): carried off and put down at the script's put_back pose,
//    where it stands until unpenalized.
//  - A state other than READY and PLAYING (INITIAL, SET, FINISHED): it stands where it is.
//  - `place` and `move`: put down at the pose (a placement for a half, a kidnap); it walks on at
//    once when the game lets it, else stands.
// Whenever it may walk again after standing or being put down, it walks straight back to its
// trajectory, turning as it goes, and follows it from there: it rejoins the point the trajectory
// has reached by the time it arrives (the trajectory's clock never stops), at no more than
// kRejoinSpeedFactor times the trajectory's speed and its turn rate.
//
// Being carried, put down or moved is a jump of the pose and no motion: odometry (derived from the
// velocities) reports nothing of it, as a walking engine would not.

#include <vector>

#include "ilm/config/game_script.hpp"
#include "ilm/sim/trajectory.hpp"

namespace ilm::sim {

class ScriptedMotion {
 public:
  /// `speed` [m/s] and `turn_rate` [rad/s] of the walk back to the trajectory (the trajectory's).
  ScriptedMotion(Trajectory trajectory, const GameScript& script, double speed, double turn_rate);

  TrajectorySample at(double t) const;  ///< any t >= 0
  const Trajectory& trajectory() const { return trajectory_; }

  static constexpr double kRejoinSpeedFactor = 1.5;

 private:
  enum class Kind { Follow, Stand, Rejoin };
  struct Segment {
    Kind kind = Kind::Follow;
    double t0 = 0.0;        ///< [s] start; a segment ends where the next starts
    Pose2 from;             ///< Stand: the pose; Rejoin: where the walk back starts
    Pose2 to;               ///< Rejoin: the trajectory's pose at t0 + duration
    double duration = 0.0;  ///< Rejoin [s]
  };

  TrajectorySample sample(const Segment& s, double t) const;
  /// The segment that holds time t (the last one starting at or before t).
  const Segment& segment_at(double t) const;
  /// Cuts the motion at t: what follows t is dropped.
  void cut_at(double t);
  /// From `pose` at time t, walk back to the trajectory.
  void rejoin(double t, const Pose2& pose);

  Trajectory trajectory_;
  double speed_, turn_rate_;
  std::vector<Segment> segments_;
};

}  // namespace ilm::sim
