#include "ilm/sim/simulated_robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ilm/config/robot_config.hpp"

namespace ilm::sim {
namespace {

Trajectory make_trajectory(const FieldMap& map, const SimConfig& config) {
  const auto shape = trajectory_shape_from_string(config.shape);
  if (!shape) throw std::invalid_argument("unknown trajectory shape '" + config.shape + "'");
  return Trajectory::make(*shape, map.dimensions(), trajectory_config_of(config));
}

GameScript game_script_of(const SimConfig& config) {
  return config.game_script.empty() ? GameScript{} : load_game_script(config.game_script);
}

}  // namespace

TrajectoryConfig trajectory_config_of(const SimConfig& config) {
  TrajectoryConfig out;
  out.speed = config.speed;
  out.turn_rate = config.turn_rate;
  out.seed = config.seed;
  out.enter_from_touch_line = true;  // the rules' start position
  out.standing_time = config.standing_time;
  out.entry_x_fraction = config.start_x_fraction;
  return out;
}

CameraModel camera_of(const SimConfig& config) {
  CameraModel out;
  out.fov_rad = config.fov * M_PI / 180.0;
  out.max_range = config.range;
  out.min_range = config.min_range;
  return out;
}

DetectionNoise detection_noise_of(const SimConfig& config) {
  DetectionNoise out;
  out.position_noise = config.noise;
  out.misclassification_rate = config.misclassification;
  out.false_positive_rate = config.false_positives;
  out.miss_rate = config.miss_rate;
  return out;
}

OdometryNoise odometry_noise_of(const SimConfig& config) {
  OdometryNoise out;
  out.increment = config.odometry_noise;
  out.reference_period = 0.01;  // the paper's 10 ms
  return out;
}

CameraViewConfig camera_view_of(const SimConfig& config) {
  const RobotConfig robot = load_robot_config(config.robot);
  CameraViewConfig out;
  out.kinematics = robot.kinematics;
  out.intrinsics = robot.camera;
  out.errors = robot.errors;
  out.head.yaw_amplitude = config.head_yaw_amplitude * M_PI / 180.0;
  out.head.frequency = config.head_scan_frequency;
  out.sway.roll_amplitude = config.sway_roll * M_PI / 180.0;
  out.sway.pitch_amplitude = config.sway_pitch * M_PI / 180.0;
  out.sway.gait_frequency = config.gait_frequency;
  out.tilt_error_time = config.tilt_error_time;
  out.max_range = config.range;
  return out;
}

std::int64_t tick_ns(std::int64_t k, double rate_hz) {
  return std::llround(static_cast<double>(k) * 1e9 / rate_hz);
}

SimulatedRobot::SimulatedRobot(const FieldMap& map, const SimConfig& config)
    : map_(map),
      config_(config),
      game_script_(game_script_of(config)),
      motion_(make_trajectory(map, config), game_script_, config.speed, config.turn_rate),
      camera_(camera_of(config)),
      detection_noise_(detection_noise_of(config)),
      odometry_noise_(odometry_noise_of(config)),
      detection_rng_(config.seed),
      stop_time_(std::numeric_limits<double>::infinity()),
      stop_ns_(std::numeric_limits<std::int64_t>::max()) {
  std::seed_seq odometry_seed{config.seed, 0x0d0u};
  odometry_rng_.seed(odometry_seed);
  if (config.camera_mode) camera_view_.emplace(camera_view_of(config), config.seed);
  if (config.duration > 0.0) stop_time_ = config.duration;
  if (config.laps > 0.0)
    stop_time_ =
        std::min(stop_time_, trajectory().entry_duration() + config.laps * trajectory().lap_duration());
  if (std::isfinite(stop_time_)) stop_ns_ = std::llround(stop_time_ * 1e9);
}

std::int64_t SimulatedRobot::next_ns() const {
  return std::min(tick_ns(frame_k_, config_.frame_rate), tick_ns(odometry_k_, config_.odometry_rate));
}

SimulatedInstant SimulatedRobot::next() {
  SimulatedInstant out;
  out.t_ns = next_ns();
  out.truth = motion_.at(static_cast<double>(out.t_ns) * 1e-9);
  if (tick_ns(frame_k_, config_.frame_rate) == out.t_ns) {
    if (camera_view_) {
      const Odometry& v = out.truth.velocity;
      const bool walking = v.v_forward != 0.0 || v.v_side != 0.0 || v.yaw_rate != 0.0;
      out.camera_frame = camera_view_->observe(map_, out.truth.pose, static_cast<double>(out.t_ns) * 1e-9,
                                               walking, detection_noise_, detection_rng_);
    } else {
      out.frame = observe(map_, out.truth.pose, camera_, detection_noise_, detection_rng_);
    }
    ++frame_k_;
  }
  if (tick_ns(odometry_k_, config_.odometry_rate) == out.t_ns) {
    out.odometry =
        noisy_odometry(out.truth.velocity, 1.0 / config_.odometry_rate, odometry_noise_, odometry_rng_);
    ++odometry_k_;
  }
  return out;
}

}  // namespace ilm::sim
