#pragma once
// Well-typed DDS samples at extreme values, for the services' handlers: every double NaN, infinite,
// negative zero, huge or subnormal now and then; stamps far in the past and future, backwards and
// with an out-of-range nanosecond field; unknown enumerators; empty, full and over-long strings and
// sequences; robot ids of nobody. Each generator says whether the service must reject the sample
// (the tests count those against the service's `dropped` counter).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ilm/dds/convert.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"
#include "mutate.hpp"

namespace ilm::fuzz {

inline double extreme_double(std::mt19937& rng) {
  using limits = std::numeric_limits<double>;
  static const std::vector<double> extremes = {limits::quiet_NaN(),
                                               limits::infinity(),
                                               -limits::infinity(),
                                               -0.0,
                                               0.0,
                                               limits::max(),
                                               limits::lowest(),
                                               limits::min(),
                                               limits::denorm_min(),
                                               1e300,
                                               -1e300,
                                               1e-300,
                                               1e9,
                                               -1e9,
                                               100.0};
  if (chance(rng, 0.6)) return std::uniform_real_distribution<double>(-8.0, 8.0)(rng);
  return pick_from(rng, extremes);
}

/// An ordinary value most of the time, so that frames get past the first checks to deeper ones.
inline double mostly_plausible(std::mt19937& rng, double lo, double hi) {
  return chance(rng, 0.85) ? std::uniform_real_distribution<double>(lo, hi)(rng) : extreme_double(rng);
}

inline bool finite(double v) {
  return std::isfinite(v);
}

/// Near `now` [s] mostly (so that the services' timelines take the samples), else anywhere; far
/// ahead only with `far_ahead` (perception does not recover from one such stamp yet, see
/// DISABLED_PerceptionRecoversFromOneFrameStampedFarAhead; fusion's EKF may step over the gap for
/// minutes, see DISABLED_IlmLocalizeSurvivesAHugeTimeGap).
inline msg::TimeStamp extreme_stamp(std::mt19937& rng, double now, bool far_ahead = true) {
  msg::TimeStamp stamp = dds::to_stamp(now + std::uniform_real_distribution<double>(-0.05, 0.05)(rng));
  switch (pick(rng, 12)) {
    case 0:
      if (far_ahead) stamp.sec(std::numeric_limits<std::int32_t>::max());
      break;
    case 1:
      stamp.sec(std::numeric_limits<std::int32_t>::min());
      break;
    case 2:
      stamp.sec(0);
      break;
    case 3:
      stamp.sec(-1);
      break;
    case 4:
      // Past the field's range: up to 4.3 s ahead.
      stamp.nanosec(chance(rng, 0.5) ? 1000000000u : std::numeric_limits<std::uint32_t>::max());
      break;
    case 5:
      stamp = dds::to_stamp(now - std::uniform_real_distribution<double>(0.0, 100.0)(rng));  // backwards
      break;
    default:
      break;
  }
  return stamp;
}

/// The service's robot most of the time; otherwise nobody's, empty, 32 characters, odd bytes.
inline std::string extreme_robot(std::mt19937& rng, const std::string& own, bool& is_own) {
  is_own = chance(rng, 0.75);
  if (is_own) return own;
  // Not "robot1\0x": a bounded IDL string ends at the NUL, so that one is robot1 on the wire.
  static const std::vector<std::string> others = {
      "", "robot2", std::string(32, 'r'), "robot1 ", "ROBOT1", "\xff\xfe", "robot10"};
  return pick_from(rng, others);
}

inline std::string extreme_text(std::mt19937& rng) {
  static const std::vector<std::string> texts = {"", "ilm", "amcl", std::string(32, 's'), "\xc3\x28", "a b"};
  return pick_from(rng, texts);
}

template <class Enum>
Enum extreme_enum(std::mt19937& rng, int count, bool& unknown) {
  unknown = chance(rng, 0.1);
  if (!unknown) return static_cast<Enum>(pick(rng, static_cast<std::size_t>(count)));
  static const std::vector<std::int64_t> values = {-1, 4, 8, 77, 255, 0x7fffffff};
  return static_cast<Enum>(values[pick(rng, values.size())]);
}

/// Detections: `unknown_type` when an item carries no IDL enumerator; `malformed` when an item is
/// malformed for the perception filter too (NaN or huge coordinates, a confidence outside [0, 1]).
struct DetectionItems {
  std::vector<msg::LandmarkDetection> items;
  bool unknown_type = false, malformed = false;
};

inline DetectionItems extreme_items(std::mt19937& rng) {
  DetectionItems out;
  static const std::vector<std::size_t> sizes = {0, 1, 2, 5, 8, 12, 40, 255, 256};
  const std::size_t n = chance(rng, 0.7) ? 3 + pick(rng, 10) : pick_from(rng, sizes);
  for (std::size_t k = 0; k < n; ++k) {
    msg::LandmarkDetection d;
    bool unknown = false;
    d.type(extreme_enum<msg::LandmarkType>(rng, 4, unknown));
    d.x(mostly_plausible(rng, -6.0, 6.0));
    d.y(mostly_plausible(rng, -6.0, 6.0));
    d.confidence(chance(rng, 0.9) ? std::uniform_real_distribution<double>(0.05, 1.0)(rng)
                                  : extreme_double(rng));
    // A point covariance now and then (zero = unknown): plausible mostly, else at extreme values.
    bool bad_covariance = false;
    if (chance(rng, 0.3)) {
      std::array<double, 4> c{};
      if (chance(rng, 0.7)) {
        const double v = std::uniform_real_distribution<double>(1e-4, 1.0)(rng);
        c = {v, 0.0, 0.0, v};
      } else {
        for (double& v : c) v = extreme_double(rng);
      }
      d.covariance(c);
      const bool given = c[0] != 0.0 || c[1] != 0.0 || c[2] != 0.0 || c[3] != 0.0;
      bad_covariance = given && (!(finite(c[0]) && finite(c[1]) && finite(c[2]) && finite(c[3])) ||
                                 !(c[0] >= 0.0) || !(c[3] >= 0.0));
    }
    out.unknown_type = out.unknown_type || unknown;
    // The perception filter's malformed input (detection_filter.hpp): 20 m is its default bound.
    out.malformed = out.malformed || unknown || !finite(d.x()) || !finite(d.y()) || std::abs(d.x()) > 20.0 ||
                    std::abs(d.y()) > 20.0 || !(d.confidence() >= 0.0 && d.confidence() <= 1.0) ||
                    bad_covariance;
    out.items.push_back(d);
  }
  return out;
}

/// A `camera_detections` frame: `malformed` when ilm-perception (run without a robot file) must
/// drop something of it: the frame as a whole (an empty or absurd camera model, an unknown
/// distortion model, a non-finite pose or angle, head and torso angles without a robot file), or a
/// pixel (not finite or outside the image, an unknown type, a confidence outside [0, 1]).
struct CameraFrameSample {
  msg::CameraDetections sample;
  bool malformed = false;
};

/// A plausible camera: 640 x 480, 460 px focal length, looking down 0.35 rad from 1.25 m.
inline msg::CameraDetections plain_camera_frame(const std::string& robot, unsigned long long frame,
                                                const msg::TimeStamp& stamp) {
  msg::CameraDetections s;
  s.robot_id(robot);
  s.frame_id(frame);
  s.stamp(stamp);
  s.camera_id("head");
  msg::CameraModel& m = s.camera();
  m.fx(460.0), m.fy(460.0), m.cx(319.5), m.cy(239.5), m.width(640), m.height(480);
  m.distortion_model(msg::DISTORTION_PLUMB_BOB);
  m.distortion({-0.1, 0.03, 0.0005, -0.0003, 0.0});
  s.has_camera_pose(true);
  s.camera_pose().z(1.25);
  s.camera_pose().pitch(0.35);
  // Three pixels well below the horizon (v about 71 here): ground points 1.5 to 3 m ahead.
  const double pixels[3][2] = {{320.0, 400.0}, {200.0, 380.0}, {450.0, 340.0}};
  for (const auto& uv : pixels) {
    msg::PixelDetection d;
    d.type(msg::LANDMARK_L);
    d.u(uv[0]);
    d.v(uv[1]);
    d.confidence(1.0);
    s.pixels().push_back(d);
  }
  return s;
}

inline CameraFrameSample extreme_camera_frame(std::mt19937& rng, const std::string& robot,
                                              unsigned long long frame, const msg::TimeStamp& stamp) {
  CameraFrameSample out{plain_camera_frame(robot, frame, stamp), false};
  msg::CameraDetections& s = out.sample;
  msg::CameraModel& m = s.camera();
  // The frame as a whole: one fault in three frames.
  switch (pick(rng, 18)) {
    case 0:
      m = msg::CameraModel{};  // no model
      out.malformed = true;
      break;
    case 1: {
      const double v = extreme_double(rng);
      m.fx(v);  // implausible unless in [1, 1e6]
      out.malformed = !(v >= 1.0 && v <= 1e6);
      break;
    }
    case 2:
      m.width(chance(rng, 0.5) ? 0u : std::numeric_limits<std::uint32_t>::max());
      out.malformed = true;
      break;
    case 3:
      m.distortion_model(static_cast<msg::DistortionModel>(chance(rng, 0.5) ? 2 : 77));
      out.malformed = true;
      break;
    case 4:
      m.distortion()[pick(rng, 5)] = chance(rng, 0.5) ? std::nan("") : 1e300;
      out.malformed = true;
      break;
    case 5: {
      const double v = extreme_double(rng);
      s.camera_pose().roll(v);
      out.malformed = !finite(v);
      break;
    }
    case 6:
      s.has_camera_pose(false);  // head and torso angles: no robot file to use them
      s.head_torso().head_pitch(mostly_plausible(rng, 0.0, 0.6));
      out.malformed = true;
      break;
    default:
      break;
  }
  // The pixels: a few at extreme values.
  static const std::vector<std::size_t> sizes = {0, 1, 2, 5, 12, 40, 256};
  const std::size_t n = chance(rng, 0.6) ? 3 : pick_from(rng, sizes);
  s.pixels().resize(std::min<std::size_t>(n, 256),
                    s.pixels().empty() ? msg::PixelDetection{} : s.pixels()[0]);
  for (std::size_t k = 3; k < s.pixels().size(); ++k) {
    s.pixels()[k].u(mostly_plausible(rng, 0.0, 640.0));
    s.pixels()[k].v(mostly_plausible(rng, 100.0, 480.0));
  }
  for (msg::PixelDetection& d : s.pixels()) {
    if (!chance(rng, 0.2)) continue;
    bool unknown = false;
    d.type(extreme_enum<msg::LandmarkType>(rng, 4, unknown));
    d.u(mostly_plausible(rng, 0.0, 640.0));
    d.v(mostly_plausible(rng, 100.0, 480.0));
    d.confidence(chance(rng, 0.8) ? 1.0 : extreme_double(rng));
  }
  for (const msg::PixelDetection& d : s.pixels())
    out.malformed = out.malformed || static_cast<int>(d.type()) < 0 || static_cast<int>(d.type()) > 3 ||
                    !(d.u() >= 0.0 && d.u() < 640.0 && d.v() >= 0.0 && d.v() < 480.0) ||
                    !(d.confidence() >= 0.0 && d.confidence() <= 1.0);
  return out;
}

inline msg::Pose2D extreme_pose(std::mt19937& rng) {
  msg::Pose2D p;
  p.x(mostly_plausible(rng, -5.0, 5.0));
  p.y(mostly_plausible(rng, -3.5, 3.5));
  p.theta(mostly_plausible(rng, -4.0, 4.0));
  return p;
}

inline bool is_finite(const msg::Pose2D& p) {
  return finite(p.x()) && finite(p.y()) && finite(p.theta());
}

inline std::array<double, 9> extreme_covariance(std::mt19937& rng) {
  std::array<double, 9> c{};
  if (chance(rng, 0.6)) {
    const double s = std::uniform_real_distribution<double>(1e-4, 1.0)(rng);
    c = {s, 0, 0, 0, s, 0, 0, 0, s};
  } else {
    for (double& v : c) v = extreme_double(rng);
  }
  return c;
}

inline msg::Odometry extreme_odometry(std::mt19937& rng, const std::string& robot, double now,
                                      bool far_ahead = true) {
  msg::Odometry o;
  o.robot_id(robot);
  o.stamp(extreme_stamp(rng, now, far_ahead));
  o.v_forward(mostly_plausible(rng, -0.6, 0.6));
  o.v_side(mostly_plausible(rng, -0.3, 0.3));
  o.yaw_rate(mostly_plausible(rng, -1.0, 1.0));
  return o;
}

inline bool velocities_finite(const msg::Odometry& o) {
  return finite(o.v_forward()) && finite(o.v_side()) && finite(o.yaw_rate());
}

inline msg::Control extreme_control(std::mt19937& rng, const std::string& robot, double now) {
  msg::Control c;
  bool unknown = false;
  c.robot_id(robot);
  // Current mostly: the services act only on commands stamped within a few seconds of now.
  c.stamp(chance(rng, 0.7) ? dds::to_stamp(now) : extreme_stamp(rng, now));
  c.command(extreme_enum<msg::ControlCommand>(rng, 3, unknown));
  c.pose(extreme_pose(rng));
  c.solver(extreme_text(rng));
  return c;
}

}  // namespace ilm::fuzz
