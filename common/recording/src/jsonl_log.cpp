#include "ilm/recording/jsonl_log.hpp"

#include <cmath>
#include <tuple>

namespace ilm::recording {
namespace {

using nlohmann::json;

/// The number at `key`, or a reason why there is none.
std::optional<std::string> number_at(const json& object, const char* key, double& out, bool required = true) {
  const auto it = object.find(key);
  if (it == object.end())
    return required ? std::optional<std::string>(std::string("missing \"") + key + "\"") : std::nullopt;
  if (!it->is_number()) return std::string("\"") + key + "\" is not a number";
  out = it->get<double>();
  return std::nullopt;
}

/// `list`[index] of a record: {"type", `x_key`, `y_key`, "confidence" (optional, 1)}, a
/// landmark's body-frame point or a camera frame's pixel.
std::optional<std::string> parse_typed_item(const json& item, const char* list, std::size_t index,
                                            const char* x_key, const char* y_key, LandmarkType& type,
                                            double& x, double& y, double& confidence) {
  const std::string where = std::string(list) + "[" + std::to_string(index) + "]: ";
  if (!item.is_object()) return where + "not an object";
  const auto type_it = item.find("type");
  if (type_it == item.end() || !type_it->is_string()) return where + "missing or non-string \"type\"";
  const auto parsed = landmark_type_from_string(type_it->get<std::string>());
  if (!parsed)
    return where + "unknown type \"" + type_it->get<std::string>() + "\" (expected L, T, X or goalpost)";
  type = *parsed;
  confidence = 1.0;
  for (const auto& [key, target, required] : {std::tuple<const char*, double*, bool>{x_key, &x, true},
                                              {y_key, &y, true},
                                              {"confidence", &confidence, false}})
    if (auto error = number_at(item, key, *target, required)) return where + *error;
  return std::nullopt;
}

std::optional<std::string> parse_landmark(const json& item, std::size_t index, Observation& out) {
  return parse_typed_item(item, "landmarks", index, "x", "y", out.type, out.p_body.x(), out.p_body.y(),
                          out.confidence);
}

std::optional<std::string> parse_pose(const json& item, const char* name, Pose2& out) {
  if (!item.is_object()) return std::string("\"") + name + "\" is not an object";
  for (const auto& [key, target] :
       {std::pair<const char*, double*>{"x", &out.x}, {"y", &out.y}, {"theta", &out.theta}})
    if (auto error = number_at(item, key, *target)) return std::string(name) + ": " + *error;
  return std::nullopt;
}

/// The numbers at `keys` of `object` (all required), or the first reason why not; `name` prefixes it.
std::optional<std::string> numbers_of(const json& object, const char* name,
                                      std::initializer_list<std::pair<const char*, double*>> keys) {
  if (!object.is_object()) return std::string("\"") + name + "\" is not an object";
  for (const auto& [key, target] : keys) {
    if (auto error = number_at(object, key, *target)) return std::string(name) + ": " + *error;
    if (!std::isfinite(*target)) return std::string(name) + ": \"" + key + "\" is not finite";
  }
  return std::nullopt;
}

std::optional<std::string> parse_intrinsics(const json& c, camera::Intrinsics& out) {
  double width = 0.0, height = 0.0;
  if (auto error = numbers_of(c, "camera",
                              {{"fx", &out.fx},
                               {"fy", &out.fy},
                               {"cx", &out.cx},
                               {"cy", &out.cy},
                               {"width", &width},
                               {"height", &height}}))
    return error;
  if (!(width >= 1.0 && width <= 16384.0 && width == std::floor(width) && height >= 1.0 &&
        height <= 16384.0 && height == std::floor(height)))
    return std::string("camera: \"width\" and \"height\" must be whole numbers in [1, 16384]");
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.model = camera::DistortionModel::PlumbBob;
  if (const auto model = c.find("distortion_model"); model != c.end()) {
    const auto parsed =
        model->is_string() ? camera::distortion_model_from_string(model->get<std::string>()) : std::nullopt;
    if (!parsed) return std::string("camera: \"distortion_model\" must be \"plumb_bob\" or \"equidistant\"");
    out.model = *parsed;
  }
  out.distortion = {};
  if (const auto d = c.find("distortion"); d != c.end()) {
    const std::size_t size = out.model == camera::DistortionModel::PlumbBob ? 5 : 4;
    if (!d->is_array() || d->size() != size)
      return "camera: \"distortion\" must be an array of " + std::to_string(size) + " numbers";
    for (std::size_t i = 0; i < size; ++i) {
      if (!(*d)[i].is_number() || !std::isfinite((*d)[i].get<double>()))
        return "camera: distortion[" + std::to_string(i) + "] is not a finite number";
      out.distortion[i] = (*d)[i].get<double>();
    }
  }
  if (const auto error = camera::check_intrinsics(out)) return "camera: " + *error;
  return std::nullopt;
}

std::optional<std::string> parse_pixel(const json& item, std::size_t index, camera::PixelDetection& out) {
  return parse_typed_item(item, "pixels", index, "u", "v", out.type, out.pixel.x(), out.pixel.y(),
                          out.confidence);
}

std::optional<std::string> parse_camera_frame(const json& j, double t, CameraFrameRecord& out) {
  out.t = t;
  camera::CameraFrame& f = out.frame;
  f.intrinsics.reset();
  f.camera_pose.reset();
  f.head = {};
  f.torso = {};
  if (const auto c = j.find("camera"); c != j.end()) {
    camera::Intrinsics intrinsics;
    if (auto error = parse_intrinsics(*c, intrinsics)) return error;
    f.intrinsics = intrinsics;
  }
  const auto pose = j.find("camera_pose"), head = j.find("head"), torso = j.find("torso");
  if (pose != j.end()) {
    if (head != j.end() || torso != j.end())
      return std::string("give either \"camera_pose\" or \"head\" and \"torso\", not both");
    camera::CameraPose p;
    if (auto error = numbers_of(
            *pose, "camera_pose",
            {{"x", &p.x}, {"y", &p.y}, {"z", &p.z}, {"roll", &p.roll}, {"pitch", &p.pitch}, {"yaw", &p.yaw}}))
      return error;
    f.camera_pose = p;
  } else if (head != j.end() && torso != j.end()) {
    if (auto error = numbers_of(*head, "head", {{"yaw", &f.head.yaw}, {"pitch", &f.head.pitch}}))
      return error;
    if (auto error = numbers_of(*torso, "torso", {{"roll", &f.torso.roll}, {"pitch", &f.torso.pitch}}))
      return error;
  } else {
    return std::string("a camera frame needs \"camera_pose\", or \"head\" and \"torso\"");
  }
  const json& pixels = j["pixels"];
  if (!pixels.is_array()) return std::string("\"pixels\" is not an array");
  f.pixels.resize(pixels.size());
  for (std::size_t i = 0; i < pixels.size(); ++i)
    if (auto error = parse_pixel(pixels[i], i, f.pixels[i])) return error;
  out.ground_truth.reset();
  if (const auto truth = j.find("ground_truth"); truth != j.end()) {
    Pose2 g;
    if (auto error = parse_pose(*truth, "ground_truth", g)) return error;
    out.ground_truth = g;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> parse_line(const std::string& line, Record& out) {
  out.kind = Record::Kind::Ignored;
  if (line.find_first_not_of(" \t\r") == std::string::npos) return std::nullopt;
  json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::string("not valid JSON");
  if (!j.is_object()) return std::string("not a JSON object");
  const bool is_frame = j.contains("landmarks"), is_odometry = j.contains("odometry"),
             is_camera_frame = j.contains("pixels");
  if (!is_frame && !is_odometry && !is_camera_frame) return std::nullopt;
  if (is_camera_frame && (is_frame || is_odometry))
    return std::string("\"pixels\" with \"landmarks\" or \"odometry\" in one record");
  double t = 0.0;
  if (auto error = number_at(j, "t", t)) return error;
  if (!std::isfinite(t)) return std::string("\"t\" is not finite");

  if (is_odometry) {
    const json& o = j["odometry"];
    if (!o.is_object()) return std::string("\"odometry\" is not an object");
    out.odometry.t = t;
    Odometry& u = out.odometry.odometry;
    for (const auto& [key, target] : {std::pair<const char*, double*>{"v_forward", &u.v_forward},
                                      {"v_side", &u.v_side},
                                      {"yaw_rate", &u.yaw_rate}})
      if (auto error = number_at(o, key, *target)) return "odometry: " + *error;
    out.kind = Record::Kind::Odometry;
    return std::nullopt;
  }
  if (is_camera_frame) {
    if (auto error = parse_camera_frame(j, t, out.camera_frame)) return error;
    out.kind = Record::Kind::CameraFrame;
    return std::nullopt;
  }
  const json& landmarks = j["landmarks"];
  if (!landmarks.is_array()) return std::string("\"landmarks\" is not an array");
  out.frame.t = t;
  out.frame.landmarks.resize(landmarks.size());
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    if (auto error = parse_landmark(landmarks[i], i, out.frame.landmarks[i])) return error;
  out.frame.ground_truth.reset();
  if (const auto truth = j.find("ground_truth"); truth != j.end()) {
    Pose2 pose;
    if (auto error = parse_pose(*truth, "ground_truth", pose)) return error;
    out.frame.ground_truth = pose;
  }
  out.kind = Record::Kind::Frame;
  return std::nullopt;
}

nlohmann::json to_json(const Pose2& pose) {
  return {{"x", pose.x}, {"y", pose.y}, {"theta", pose.theta}};
}

nlohmann::json to_json(const FrameRecord& frame) {
  json landmarks = json::array();
  for (const auto& o : frame.landmarks)
    landmarks.push_back({{"type", std::string(to_string(o.type))},
                         {"x", o.p_body.x()},
                         {"y", o.p_body.y()},
                         {"confidence", o.confidence}});
  json j = {{"t", frame.t}, {"landmarks", std::move(landmarks)}};
  if (frame.ground_truth) j["ground_truth"] = to_json(*frame.ground_truth);
  return j;
}

nlohmann::json to_json(const CameraFrameRecord& r) {
  const camera::CameraFrame& f = r.frame;
  json j = {{"t", r.t}};
  if (f.intrinsics) {
    const camera::Intrinsics& c = *f.intrinsics;
    json d = json::array();
    const std::size_t size = c.model == camera::DistortionModel::PlumbBob ? 5 : 4;
    for (std::size_t i = 0; i < size; ++i) d.push_back(c.distortion[i]);
    j["camera"] = {{"fx", c.fx},
                   {"fy", c.fy},
                   {"cx", c.cx},
                   {"cy", c.cy},
                   {"width", c.width},
                   {"height", c.height},
                   {"distortion_model", camera::to_string(c.model)},
                   {"distortion", std::move(d)}};
  }
  if (f.camera_pose) {
    const camera::CameraPose& p = *f.camera_pose;
    j["camera_pose"] = {{"x", p.x},       {"y", p.y},         {"z", p.z},
                        {"roll", p.roll}, {"pitch", p.pitch}, {"yaw", p.yaw}};
  } else {
    j["head"] = {{"yaw", f.head.yaw}, {"pitch", f.head.pitch}};
    j["torso"] = {{"roll", f.torso.roll}, {"pitch", f.torso.pitch}};
  }
  json pixels = json::array();
  for (const auto& d : f.pixels)
    pixels.push_back({{"type", std::string(to_string(d.type))},
                      {"u", d.pixel.x()},
                      {"v", d.pixel.y()},
                      {"confidence", d.confidence}});
  j["pixels"] = std::move(pixels);
  if (r.ground_truth) j["ground_truth"] = to_json(*r.ground_truth);
  return j;
}

nlohmann::json to_json(const OdometryRecord& r) {
  return {{"t", r.t},
          {"odometry",
           {{"v_forward", r.odometry.v_forward},
            {"v_side", r.odometry.v_side},
            {"yaw_rate", r.odometry.yaw_rate}}}};
}

}  // namespace ilm::recording
