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

std::optional<std::string> parse_landmark(const json& item, std::size_t index, Observation& out) {
  const std::string where = "landmarks[" + std::to_string(index) + "]: ";
  if (!item.is_object()) return where + "not an object";
  const auto type_it = item.find("type");
  if (type_it == item.end() || !type_it->is_string()) return where + "missing or non-string \"type\"";
  const auto type = landmark_type_from_string(type_it->get<std::string>());
  if (!type)
    return where + "unknown type \"" + type_it->get<std::string>() + "\" (expected L, T, X or goalpost)";
  out.type = *type;
  out.confidence = 1.0;
  for (const auto& [key, target, required] :
       {std::tuple<const char*, double*, bool>{"x", &out.p_body.x(), true},
        {"y", &out.p_body.y(), true},
        {"confidence", &out.confidence, false}})
    if (auto error = number_at(item, key, *target, required)) return where + *error;
  return std::nullopt;
}

std::optional<std::string> parse_pose(const json& item, const char* name, Pose2& out) {
  if (!item.is_object()) return std::string("\"") + name + "\" is not an object";
  for (const auto& [key, target] :
       {std::pair<const char*, double*>{"x", &out.x}, {"y", &out.y}, {"theta", &out.theta}})
    if (auto error = number_at(item, key, *target)) return std::string(name) + ": " + *error;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> parse_line(const std::string& line, Record& out) {
  out.kind = Record::Kind::Ignored;
  if (line.find_first_not_of(" \t\r") == std::string::npos) return std::nullopt;
  json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::string("not valid JSON");
  if (!j.is_object()) return std::string("not a JSON object");
  const bool is_frame = j.contains("landmarks"), is_odometry = j.contains("odometry");
  if (!is_frame && !is_odometry) return std::nullopt;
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

nlohmann::json to_json(const OdometryRecord& r) {
  return {{"t", r.t},
          {"odometry",
           {{"v_forward", r.odometry.v_forward},
            {"v_side", r.odometry.v_side},
            {"yaw_rate", r.odometry.yaw_rate}}}};
}

}  // namespace ilm::recording
