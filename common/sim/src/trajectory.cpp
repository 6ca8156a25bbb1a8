#include "ilm/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace ilm::sim {
namespace {

std::vector<Eigen::Vector2d> scaled(const FieldDimensions& f, std::initializer_list<Eigen::Vector2d> unit) {
  // Unit coordinates: +-1 is the goal line / touch line.
  std::vector<Eigen::Vector2d> out;
  for (const auto& u : unit) out.emplace_back(u.x() * f.field_length / 2.0, u.y() * f.field_width / 2.0);
  return out;
}

/// Goes out along `path` and back along the same legs, so open shapes become closed laps.
std::vector<Eigen::Vector2d> there_and_back(std::vector<Eigen::Vector2d> path) {
  for (int i = static_cast<int>(path.size()) - 2; i > 0; --i) path.push_back(path[i]);
  return path;
}

}  // namespace

std::optional<TrajectoryShape> trajectory_shape_from_string(const std::string& name) {
  if (name == "rectangle") return TrajectoryShape::Rectangle;
  if (name == "c") return TrajectoryShape::C;
  if (name == "x") return TrajectoryShape::X;
  if (name == "zigzag") return TrajectoryShape::Zigzag;
  if (name == "random_walk") return TrajectoryShape::RandomWalk;
  return std::nullopt;
}

std::string to_string(TrajectoryShape shape) {
  switch (shape) {
    case TrajectoryShape::Rectangle:
      return "rectangle";
    case TrajectoryShape::C:
      return "c";
    case TrajectoryShape::X:
      return "x";
    case TrajectoryShape::Zigzag:
      return "zigzag";
    case TrajectoryShape::RandomWalk:
      return "random_walk";
  }
  return "unknown";
}

Trajectory Trajectory::make(TrajectoryShape shape, const FieldDimensions& f, const TrajectoryConfig& config) {
  const std::vector<Eigen::Vector2d> path = waypoints_of(shape, f, config);
  std::optional<Eigen::Vector2d> entry;
  if (config.enter_from_touch_line) {
    entry = Eigen::Vector2d(-std::clamp(config.entry_x_fraction, 0.0, 1.0) * f.field_length / 2.0,
                            path[0].y() >= 0.0 ? f.field_width / 2.0 : -f.field_width / 2.0);
  }
  return Trajectory(path, config, entry);
}

std::vector<Eigen::Vector2d> Trajectory::waypoints_of(TrajectoryShape shape, const FieldDimensions& f,
                                                      const TrajectoryConfig& config) {
  switch (shape) {
    case TrajectoryShape::Rectangle: {
      // The four goal-area L corners: (+-(L/2 - goal_area_length), +-goal_area_width/2).
      const double x = f.field_length / 2.0 - f.goal_area_length, y = f.goal_area_width / 2.0;
      return {{-x, -y}, {x, -y}, {x, y}, {-x, y}};
    }
    case TrajectoryShape::C:
      return there_and_back(scaled(f, {{0.45, 0.6}, {-0.45, 0.6}, {-0.45, -0.6}, {0.45, -0.6}}));
    case TrajectoryShape::X:
      return scaled(f, {{-0.5, -0.6}, {0.5, 0.6}, {0.5, -0.6}, {-0.5, 0.6}});
    case TrajectoryShape::Zigzag:
      return there_and_back(scaled(f, {{-0.6, -0.6}, {-0.3, 0.6}, {0.0, -0.6}, {0.3, 0.6}, {0.6, -0.6}}));
    case TrajectoryShape::RandomWalk: {
      std::mt19937 rng(config.seed);
      std::uniform_real_distribution<double> ux(-0.8, 0.8);
      std::vector<Eigen::Vector2d> points;
      for (int i = 0; i < std::max(config.random_waypoints, 2); ++i)
        points.emplace_back(ux(rng) * f.field_length / 2.0, ux(rng) * f.field_width / 2.0);
      return points;
    }
  }
  throw std::invalid_argument("unknown trajectory shape");
}

void Trajectory::append_walk(std::vector<Segment>& segments, double& t, Pose2& pose,
                             const Eigen::Vector2d& to, const TrajectoryConfig& config) {
  const Eigen::Vector2d leg = to - pose.translation();
  const double duration = leg.norm() / config.speed;
  if (duration <= 0.0) return;
  segments.push_back({t, duration, pose, {config.speed, 0.0, 0.0}});
  t += duration;
  pose.x = to.x();
  pose.y = to.y();
}

void Trajectory::append_turn(std::vector<Segment>& segments, double& t, Pose2& pose, double heading,
                             const TrajectoryConfig& config) {
  const double turn = wrap_angle(heading - pose.theta);
  if (std::abs(turn) <= 1e-12) return;
  const double duration = std::abs(turn) / config.turn_rate;
  segments.push_back({t, duration, pose, {0.0, 0.0, turn / duration}});
  t += duration;
  pose.theta = wrap_angle(pose.theta + turn);
}

Trajectory::Trajectory(const std::vector<Eigen::Vector2d>& waypoints, const TrajectoryConfig& config,
                       std::optional<Eigen::Vector2d> entry)
    : waypoints_(waypoints) {
  if (waypoints.size() < 2) throw std::invalid_argument("a trajectory needs at least two waypoints");
  if (!(config.speed > 0.0) || !(config.turn_rate > 0.0))
    throw std::invalid_argument("trajectory speed and turn rate must be positive");
  const auto heading_between = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::atan2(b.y() - a.y(), b.x() - a.x());
  };
  const std::size_t n = waypoints.size();
  const double first_heading = heading_between(waypoints[0], waypoints[1 % n]);
  if (entry) {
    // Face the field from the touch line, walk to the first waypoint, turn onto the first leg.
    Pose2 pose{entry->x(), entry->y(), entry->y() > 0.0 ? -M_PI / 2.0 : M_PI / 2.0};
    double t = 0.0;
    if (config.standing_time > 0.0) {
      entry_segments_.push_back({t, config.standing_time, pose, {0.0, 0.0, 0.0}});
      t += config.standing_time;
    }
    append_turn(entry_segments_, t, pose, heading_between(*entry, waypoints[0]), config);
    append_walk(entry_segments_, t, pose, waypoints[0], config);
    append_turn(entry_segments_, t, pose, first_heading, config);
    entry_duration_ = t;
  }
  double t = 0.0;
  Pose2 pose{waypoints[0].x(), waypoints[0].y(), first_heading};
  for (std::size_t i = 0; i < n; ++i) {
    append_walk(segments_, t, pose, waypoints[(i + 1) % n], config);
    append_turn(segments_, t, pose, heading_between(waypoints[(i + 1) % n], waypoints[(i + 2) % n]), config);
  }
  lap_duration_ = t;
}

TrajectorySample Trajectory::sample(const std::vector<Segment>& segments, double local) {
  const Segment* seg = &segments.back();
  for (const Segment& s : segments)
    if (local < s.t0 + s.duration) {
      seg = &s;
      break;
    }
  const double dt = std::clamp(local - seg->t0, 0.0, seg->duration);
  TrajectorySample out;
  out.velocity = seg->velocity;
  const double c = std::cos(seg->start.theta), s = std::sin(seg->start.theta);
  out.pose.x = seg->start.x + c * seg->velocity.v_forward * dt;
  out.pose.y = seg->start.y + s * seg->velocity.v_forward * dt;
  out.pose.theta = wrap_angle(seg->start.theta + seg->velocity.yaw_rate * dt);
  return out;
}

TrajectorySample Trajectory::at(double t) const {
  t = std::max(t, 0.0);
  if (t < entry_duration_) return sample(entry_segments_, t);
  return sample(segments_, std::fmod(t - entry_duration_, lap_duration_));
}

}  // namespace ilm::sim
