#include "ilm/dds/camera_convert.hpp"

#include <cmath>
#include <stdexcept>

#include "ilm/dds/convert.hpp"

namespace ilm::dds {
namespace {

/// An enumerator outside the IDL's: the detection filter counts it as unknown_type.
constexpr auto kUnknownType = static_cast<LandmarkType>(0xFF);
constexpr std::size_t kMaxPixels = 256;  // the IDL's bound

CameraSampleError error(CameraSampleFault fault, std::string reason) {
  return {fault, std::move(reason)};
}

bool all_zero(const msg::CameraModel& m) {
  if (m.fx() != 0.0 || m.fy() != 0.0 || m.cx() != 0.0 || m.cy() != 0.0 || m.width() != 0 || m.height() != 0)
    return false;
  for (double k : m.distortion())
    if (k != 0.0) return false;
  return true;
}

bool finite(std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

const char* to_string(CameraSampleFault fault) {
  switch (fault) {
    case CameraSampleFault::NoModel:
      return "camera_no_model";
    case CameraSampleFault::BadModel:
      return "camera_bad_model";
    case CameraSampleFault::BadPose:
      return "camera_bad_pose";
    case CameraSampleFault::Count:
      break;
  }
  return "camera_unknown";
}

std::optional<CameraSampleError> intrinsics_from_msg(const msg::CameraModel& m, camera::Intrinsics& out) {
  if (all_zero(m)) return error(CameraSampleFault::NoModel, "the camera model is empty (all zero)");
  switch (m.distortion_model()) {
    case msg::DISTORTION_PLUMB_BOB:
      out.model = camera::DistortionModel::PlumbBob;
      break;
    case msg::DISTORTION_EQUIDISTANT:
      out.model = camera::DistortionModel::Equidistant;
      break;
    default:
      return error(CameraSampleFault::BadModel,
                   "unknown distortion model " + std::to_string(static_cast<int>(m.distortion_model())));
  }
  if (m.width() == 0 || m.height() == 0 || m.width() > kMaxImageSide || m.height() > kMaxImageSide)
    return error(CameraSampleFault::BadModel, "image size " + std::to_string(m.width()) + " x " +
                                                  std::to_string(m.height()) + " outside 1.." +
                                                  std::to_string(kMaxImageSide));
  out.fx = m.fx();
  out.fy = m.fy();
  out.cx = m.cx();
  out.cy = m.cy();
  out.width = static_cast<int>(m.width());
  out.height = static_cast<int>(m.height());
  for (std::size_t i = 0; i < out.distortion.size(); ++i) out.distortion[i] = m.distortion()[i];
  if (const auto reason = camera::check_intrinsics(out)) return error(CameraSampleFault::BadModel, *reason);
  if (!(out.fx >= 1.0 && out.fx <= kMaxFocalLength && out.fy >= 1.0 && out.fy <= kMaxFocalLength))
    return error(CameraSampleFault::BadModel, "focal lengths outside [1, 1e6] px");
  if (!(out.cx >= 0.0 && out.cx <= out.width && out.cy >= 0.0 && out.cy <= out.height))
    return error(CameraSampleFault::BadModel, "principal point outside the image");
  for (double k : out.distortion)
    if (!(std::abs(k) <= kMaxDistortionCoefficient))
      return error(CameraSampleFault::BadModel, "a distortion coefficient above 1e3 in magnitude");
  return std::nullopt;
}

msg::CameraModel to_msg(const camera::Intrinsics& c) {
  msg::CameraModel m;
  m.fx(c.fx);
  m.fy(c.fy);
  m.cx(c.cx);
  m.cy(c.cy);
  m.width(static_cast<std::uint32_t>(std::max(0, c.width)));
  m.height(static_cast<std::uint32_t>(std::max(0, c.height)));
  m.distortion_model(c.model == camera::DistortionModel::Equidistant ? msg::DISTORTION_EQUIDISTANT
                                                                     : msg::DISTORTION_PLUMB_BOB);
  for (std::size_t i = 0; i < c.distortion.size(); ++i) m.distortion()[i] = c.distortion[i];
  return m;
}

std::optional<CameraSampleError> from_msg(const msg::CameraDetections& sample, camera::CameraFrame& out) {
  camera::Intrinsics intrinsics;
  if (auto e = intrinsics_from_msg(sample.camera(), intrinsics)) return e;
  out.intrinsics = intrinsics;
  out.camera_pose.reset();
  out.head = {};
  out.torso = {};
  if (sample.has_camera_pose()) {
    const msg::CameraPose3D& p = sample.camera_pose();
    if (!finite({p.x(), p.y(), p.z(), p.roll(), p.pitch(), p.yaw()}))
      return error(CameraSampleFault::BadPose, "camera_pose is not finite");
    out.camera_pose = camera::CameraPose{p.x(), p.y(), p.z(), p.roll(), p.pitch(), p.yaw()};
  } else {
    const msg::HeadTorsoAngles& a = sample.head_torso();
    if (!finite({a.head_yaw(), a.head_pitch(), a.torso_roll(), a.torso_pitch()}))
      return error(CameraSampleFault::BadPose, "head or torso angles are not finite");
    out.head = {a.head_yaw(), a.head_pitch()};
    out.torso = {a.torso_roll(), a.torso_pitch()};
  }
  out.pixels.clear();
  out.pixels.reserve(sample.pixels().size());
  for (const msg::PixelDetection& d : sample.pixels()) {
    const auto type = from_msg(d.type());
    out.pixels.push_back({type ? *type : kUnknownType, Eigen::Vector2d(d.u(), d.v()), d.confidence()});
  }
  return std::nullopt;
}

msg::CameraDetections to_msg(const camera::CameraFrame& frame, const std::string& robot_id,
                             const msg::TimeStamp& stamp, unsigned long long frame_id,
                             const std::string& camera_id) {
  if (!frame.intrinsics)
    throw std::invalid_argument("a camera_detections sample needs the frame's intrinsics");
  msg::CameraDetections s;
  s.robot_id(robot_id);
  s.stamp(stamp);
  s.frame_id(frame_id);
  s.camera_id(camera_id);
  s.camera(to_msg(*frame.intrinsics));
  s.has_camera_pose(frame.camera_pose.has_value());
  if (frame.camera_pose) {
    const camera::CameraPose& p = *frame.camera_pose;
    msg::CameraPose3D& m = s.camera_pose();
    m.x(p.x), m.y(p.y), m.z(p.z), m.roll(p.roll), m.pitch(p.pitch), m.yaw(p.yaw);
  }
  msg::HeadTorsoAngles& a = s.head_torso();
  a.head_yaw(frame.head.yaw), a.head_pitch(frame.head.pitch);
  a.torso_roll(frame.torso.roll), a.torso_pitch(frame.torso.pitch);
  s.pixels().reserve(std::min(frame.pixels.size(), kMaxPixels));
  for (const camera::PixelDetection& p : frame.pixels) {
    if (s.pixels().size() == kMaxPixels) break;
    msg::PixelDetection d;
    d.type(to_msg(p.type));
    d.u(p.pixel.x());
    d.v(p.pixel.y());
    d.confidence(p.confidence);
    s.pixels().push_back(d);
  }
  return s;
}

}  // namespace ilm::dds
