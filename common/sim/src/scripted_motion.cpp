#include "ilm/sim/scripted_motion.hpp"

#include <algorithm>
#include <cmath>

namespace ilm::sim {
namespace {

/// [s] the shortest walk back: a robot put down right on its trajectory still takes a step.
constexpr double kMinRejoinDuration = 0.2;

bool game_lets_walk(GameState state) {
  return state == GameState::Ready || state == GameState::Playing;
}

}  // namespace

ScriptedMotion::ScriptedMotion(Trajectory trajectory, const GameScript& script, double speed,
                               double turn_rate)
    : trajectory_(std::move(trajectory)), speed_(speed), turn_rate_(turn_rate) {
  segments_.push_back({Kind::Follow, 0.0, {}, {}, 0.0});
  bool game_walks = true;  // before the script's first state: as without a game
  bool penalized = false;
  for (const GameScriptEvent& e : script.events) {
    const bool walked = game_walks && !penalized;
    if (e.state) game_walks = game_lets_walk(*e.state);
    if (e.penalize != 0) penalized = true;  // motion in SET included: a penalized robot stands
    if (e.unpenalize) penalized = false;
    const bool walks = game_walks && !penalized;
    const Pose2 now = sample(segment_at(e.t), e.t).pose;
    const std::optional<Pose2>& put_down = e.put_back ? e.put_back : e.place ? e.place : e.move;
    if (!put_down && walked == walks) continue;
    const Pose2 from = put_down ? *put_down : now;
    cut_at(e.t);
    if (walks)
      rejoin(e.t, from);
    else
      segments_.push_back({Kind::Stand, e.t, from, {}, 0.0});
  }
}

void ScriptedMotion::cut_at(double t) {
  while (!segments_.empty() && segments_.back().t0 >= t) segments_.pop_back();
}

void ScriptedMotion::rejoin(double t, const Pose2& pose) {
  // The point of the trajectory the robot can reach by the time the trajectory gets there:
  // lengthen the walk until it is long enough (converges while the walk back is faster than the
  // trajectory moves away).
  const double max_speed = kRejoinSpeedFactor * speed_, max_turn = kRejoinSpeedFactor * turn_rate_;
  double duration = kMinRejoinDuration;
  Pose2 to = trajectory_.at(t + duration).pose;
  for (int k = 0; k < 200; ++k) {
    const double needed =
        std::max(position_distance(pose, to) / max_speed, heading_distance(pose, to) / max_turn);
    if (needed <= duration) break;
    duration = needed;
    to = trajectory_.at(t + duration).pose;
  }
  segments_.push_back({Kind::Rejoin, t, pose, to, duration});
  segments_.push_back({Kind::Follow, t + duration, {}, {}, 0.0});
}

const ScriptedMotion::Segment& ScriptedMotion::segment_at(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double time, const Segment& s) { return time < s.t0; });
  return it == segments_.begin() ? segments_.front() : *std::prev(it);
}

TrajectorySample ScriptedMotion::sample(const Segment& s, double t) const {
  switch (s.kind) {
    case Kind::Follow:
      return trajectory_.at(t);
    case Kind::Stand:
      return {s.from, {}};
    case Kind::Rejoin: {
      const double f = std::clamp((t - s.t0) / s.duration, 0.0, 1.0);
      const double turn = wrap_angle(s.to.theta - s.from.theta);
      TrajectorySample out;
      out.pose = {s.from.x + f * (s.to.x - s.from.x), s.from.y + f * (s.to.y - s.from.y),
                  wrap_angle(s.from.theta + f * turn)};
      // A straight walk at constant speed in the field, turning evenly: in the body frame the
      // velocity turns the other way.
      const double vx = (s.to.x - s.from.x) / s.duration, vy = (s.to.y - s.from.y) / s.duration;
      const double c = std::cos(out.pose.theta), sn = std::sin(out.pose.theta);
      out.velocity.v_forward = c * vx + sn * vy;
      out.velocity.v_side = -sn * vx + c * vy;
      out.velocity.yaw_rate = turn / s.duration;
      return out;
    }
  }
  return trajectory_.at(t);
}

TrajectorySample ScriptedMotion::at(double t) const {
  return sample(segment_at(t), t);
}

}  // namespace ilm::sim
