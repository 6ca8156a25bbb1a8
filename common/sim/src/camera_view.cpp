#include "ilm/sim/camera_view.hpp"

#include <algorithm>
#include <cmath>

namespace ilm::sim {

HeadTorso true_head_torso(const CameraViewConfig& c, double t, bool walking) {
  HeadTorso out;
  const double phase = 2.0 * M_PI * c.head.frequency * t;
  out.head.yaw = c.head.yaw_amplitude * std::sin(phase);
  // The distance of interest: far ahead at the sweep's centre, near at its ends (where a robot
  // looks at the lines beside it), as a smooth function of the sweep's phase.
  const double sideways = std::sin(phase) * std::sin(phase);
  const double focus = c.head.focus_far + (c.head.focus_near - c.head.focus_far) * sideways;
  const camera::CameraPose level = camera::camera_pose_of(c.kinematics, {}, {});
  out.head.pitch = std::atan2(level.z, focus) - c.kinematics.camera_mount_pitch;
  if (walking) {
    const double step = 2.0 * M_PI * c.sway.gait_frequency * t;
    out.torso.roll = c.sway.roll_amplitude * std::sin(0.5 * step);
    out.torso.pitch = c.sway.pitch_amplitude * std::sin(step);
  }
  return out;
}

CameraView::CameraView(const CameraViewConfig& config, std::uint32_t seed) : config_(config) {
  std::seed_seq sensor_seed{seed, 0xca3u};
  sensor_rng_.seed(sensor_seed);
}

CameraSimFrame CameraView::observe(const FieldMap& map, const Pose2& T_world_body, double t, bool walking,
                                   const DetectionNoise& noise, std::mt19937& rng) {
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const camera::SensorErrors& e = config_.errors;
  // The IMU's tilt error: first-order Gauss-Markov, stationary sigma imu_tilt_sigma.
  if (!started_) {
    tilt_error_roll_ = e.imu_tilt_sigma * gaussian(sensor_rng_);
    tilt_error_pitch_ = e.imu_tilt_sigma * gaussian(sensor_rng_);
    started_ = true;
  } else {
    const double phi = std::exp(-std::max(t - last_t_, 0.0) / config_.tilt_error_time);
    const double drive = e.imu_tilt_sigma * std::sqrt(1.0 - phi * phi);
    tilt_error_roll_ = phi * tilt_error_roll_ + drive * gaussian(sensor_rng_);
    tilt_error_pitch_ = phi * tilt_error_pitch_ + drive * gaussian(sensor_rng_);
  }
  last_t_ = t;

  CameraSimFrame out;
  out.truth = true_head_torso(config_, t, walking);
  const camera::CameraPose pose = camera::camera_pose_of(config_.kinematics, out.truth.head, out.truth.torso);
  camera::CameraFrame& f = out.reported;
  f.intrinsics = config_.intrinsics;
  f.head = {out.truth.head.yaw + e.head_yaw_sigma * gaussian(sensor_rng_),
            out.truth.head.pitch + e.head_pitch_sigma * gaussian(sensor_rng_)};
  f.torso = {out.truth.torso.roll + tilt_error_roll_, out.truth.torso.pitch + tilt_error_pitch_};

  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> any_type(0, kLandmarkTypeCount - 1);
  std::uniform_int_distribution<int> other_type(0, kLandmarkTypeCount - 2);
  const camera::Intrinsics& c = config_.intrinsics;
  for (const Landmark& l : map.landmarks()) {
    const Eigen::Vector2d p_body = T_world_body.inverse_transform(l.p_world);
    if (p_body.norm() > config_.max_range) continue;
    // A goal post is detected at its foot, on the ground like the line features.
    const auto pixel = camera::project_to_pixel(c, pose, Eigen::Vector3d(p_body.x(), p_body.y(), 0.0));
    if (!pixel) continue;
    // Every draw for every visible landmark, so that one rate does not shift the others' noise.
    const double miss_draw = unit(rng), class_draw = unit(rng);
    const int wrong_type = other_type(rng);
    const Eigen::Vector2d jitter(gaussian(sensor_rng_), gaussian(sensor_rng_));
    if (miss_draw < noise.miss_rate) continue;
    const Eigen::Vector2d measured = *pixel + e.pixel_sigma * jitter;
    if (!c.contains(measured)) continue;  // noise pushed it off the image's edge
    camera::PixelDetection d;
    d.pixel = measured;
    d.type = l.type;
    if (class_draw < noise.misclassification_rate)
      d.type =
          static_cast<LandmarkType>(wrong_type >= static_cast<int>(l.type) ? wrong_type + 1 : wrong_type);
    f.pixels.push_back(d);
    out.true_landmark.push_back(l.id);
  }
  if (noise.false_positive_rate > 0.0) {
    // Spurious detections anywhere in the lower two thirds of the image (a detector's false
    // positives are on the field, mostly; those above the horizon the projection refuses).
    std::poisson_distribution<int> spurious_count(noise.false_positive_rate);
    const int n = spurious_count(rng);
    std::uniform_real_distribution<double> u(0.0, c.width), v(c.height / 3.0, c.height);
    for (int k = 0; k < n; ++k) {
      camera::PixelDetection d;
      d.pixel = {u(rng), v(rng)};
      d.type = static_cast<LandmarkType>(any_type(rng));
      f.pixels.push_back(d);
      out.true_landmark.push_back(-1);
    }
  }
  // A detector reports in no particular order: shuffle pixels and their truth together.
  std::vector<std::size_t> order(f.pixels.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<camera::PixelDetection> pixels;
  std::vector<int> truth;
  for (std::size_t i : order) {
    pixels.push_back(f.pixels[i]);
    truth.push_back(out.true_landmark[i]);
  }
  f.pixels = std::move(pixels);
  out.true_landmark = std::move(truth);
  return out;
}

}  // namespace ilm::sim
