#pragma once
// Robot trajectories on the field for simulation: the paper's rectangle through the four
// goal-area corners (paper, "Simulation"), the C, X and zigzag shapes of its field test (paper,
// "Field Test"), and a seeded random walk. The robot walks each straight leg facing its direction
// of travel and turns in place at the corners; the path repeats (laps).

#include <optional>
#include <string>
#include <vector>

#include "ilm/core/fusion/pose_ekf.hpp"
#include "ilm/core/model/field_map.hpp"

namespace ilm::sim {

enum class TrajectoryShape { Rectangle, C, X, Zigzag, RandomWalk };

/// "rectangle", "c", "x", "zigzag", "random_walk".
std::optional<TrajectoryShape> trajectory_shape_from_string(const std::string& name);
std::string to_string(TrajectoryShape shape);

struct TrajectoryConfig {
  double speed = 0.5;      ///< [m/s] walking speed on straight legs
  double turn_rate = 1.0;  ///< [rad/s] turning in place at corners
  unsigned seed = 1;       ///< random walk only
  int random_waypoints = 12;
  /// Start as the rules require (paper, "Global Localization"): on the own half's touch line
  /// (at entry_x_fraction, by default halfway between the centre and the goal line, on the side of
  /// the first waypoint), facing the
  /// field, standing for `standing_time` (the robot waits for the game to start), then walk onto the lap.
  bool enter_from_touch_line = true;
  double standing_time = 2.0;  ///< [s]
  /// Where on the touch line it starts: x = -entry_x_fraction * field_length / 2 (0 the halfway
  /// line, 1 the goal line; 0.5, the default, halfway between). Several simulated robots of a
  /// team start apart with different values. In [0, 1].
  double entry_x_fraction = 0.5;
};

/// The true state at one instant.
struct TrajectorySample {
  Pose2 pose;         ///< T_world_body
  Odometry velocity;  ///< true body-frame velocities
};

class Trajectory {
 public:
  /// Closed path through `waypoints` (the last leg returns to the first waypoint), entered from
  /// `entry` when given (walked once, before the first lap).
  Trajectory(const std::vector<Eigen::Vector2d>& waypoints, const TrajectoryConfig& config,
             std::optional<Eigen::Vector2d> entry = std::nullopt);
  static Trajectory make(TrajectoryShape shape, const FieldDimensions& field, const TrajectoryConfig& config);

  double lap_duration() const { return lap_duration_; }      ///< [s]
  double entry_duration() const { return entry_duration_; }  ///< [s] walking in before the first lap
  TrajectorySample at(double t) const;                       ///< any t >= 0; laps repeat
  const std::vector<Eigen::Vector2d>& waypoints() const { return waypoints_; }

 private:
  struct Segment {
    double t0, duration;
    Pose2 start;
    Odometry velocity;  // constant over the segment
  };
  std::vector<Eigen::Vector2d> waypoints_;
  static std::vector<Eigen::Vector2d> waypoints_of(TrajectoryShape shape, const FieldDimensions& field,
                                                   const TrajectoryConfig& config);
  static TrajectorySample sample(const std::vector<Segment>& segments, double t);
  static void append_walk(std::vector<Segment>& segments, double& t, Pose2& pose, const Eigen::Vector2d& to,
                          const TrajectoryConfig& config);
  static void append_turn(std::vector<Segment>& segments, double& t, Pose2& pose, double heading,
                          const TrajectoryConfig& config);
  std::vector<Segment> entry_segments_, segments_;
  double entry_duration_ = 0.0, lap_duration_ = 0.0;
};

}  // namespace ilm::sim
