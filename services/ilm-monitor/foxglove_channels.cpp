#include "foxglove_channels.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace ilm::foxglove {
namespace {

using nlohmann::json;

json time_json(double stamp) {
  const double sec = std::floor(stamp);
  return {{"sec", static_cast<std::int64_t>(sec)},
          {"nsec", static_cast<std::int64_t>(std::llround((stamp - sec) * 1e9))}};
}

json pose_json(double x, double y, double theta) {
  return {
      {"position", {{"x", x}, {"y", y}, {"z", 0.0}}},
      {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(theta / 2.0)}, {"w", std::cos(theta / 2.0)}}}};
}

json colour(double r, double g, double b, double a = 1.0) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

json type_colour(const std::string& type) {
  if (type == "L") return colour(1.0, 0.84, 0.31);
  if (type == "T") return colour(0.31, 0.76, 0.97);
  if (type == "X") return colour(0.94, 0.38, 0.57);
  return colour(1.0, 1.0, 1.0);
}

json point(double x, double y) {
  return {{"x", x}, {"y", y}, {"z", 0.0}};
}

/// A line primitive of SceneUpdate: type 2 is LINE_LIST (pairs of points).
json line_list(const json& points, const json& line_colour, double thickness) {
  return {{"type", 2},
          {"pose", pose_json(0.0, 0.0, 0.0)},
          {"thickness", thickness},
          {"scale_invariant", false},
          {"points", points},
          {"color", line_colour},
          {"colors", json::array()},
          {"indices", json::array()}};
}

json sphere(double x, double y, double size, const json& c) {
  return {{"pose", pose_json(x, y, 0.0)}, {"size", {{"x", size}, {"y", size}, {"z", size}}}, {"color", c}};
}

json entity(const std::string& id, double stamp, json spheres, json lines) {
  return {{"timestamp", time_json(stamp)},
          {"frame_id", "field"},
          {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false},
          {"metadata", json::array()},
          {"arrows", json::array()},
          {"cubes", json::array()},
          {"spheres", std::move(spheres)},
          {"cylinders", json::array()},
          {"lines", std::move(lines)},
          {"triangles", json::array()},
          {"texts", json::array()},
          {"models", json::array()}};
}

const char* kTimeSchema =
    R"({"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}})";

std::string pose_in_frame_schema() {
  return std::string(R"({"title":"foxglove.PoseInFrame","type":"object","properties":{"timestamp":)") +
         kTimeSchema +
         R"(,"frame_id":{"type":"string"},"pose":{"type":"object","properties":{"position":{"type":"object",)"
         R"("properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"orientation":)"
         R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},)"
         R"("w":{"type":"number"}}}}}}})";
}

std::string scene_update_schema() {
  return std::string(
             R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array"},)"
             R"("entities":{"type":"array","items":{"type":"object","properties":{"timestamp":)") +
         kTimeSchema +
         R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"spheres":{"type":"array"},"lines":{"type":"array"}}}}}})";
}

}  // namespace

std::vector<web::FoxgloveChannel> channels() {
  const std::string pose = pose_in_frame_schema(), scene = scene_update_schema();
  return {{kPose, "/ilm/pose", "foxglove.PoseInFrame", pose},
          {kTruth, "/ilm/truth", "foxglove.PoseInFrame", pose},
          {kOdometry, "/ilm/odometry", "foxglove.PoseInFrame", pose},
          {kDetections, "/ilm/detections", "foxglove.SceneUpdate", scene},
          {kField, "/ilm/field", "foxglove.SceneUpdate", scene},
          {kState, "/ilm/state", "ilm.LiveState", R"({"title":"ilm.LiveState","type":"object"})"}};
}

std::string pose_in_frame(const Pose2& pose, double stamp) {
  return json{
      {"timestamp", time_json(stamp)}, {"frame_id", "field"}, {"pose", pose_json(pose.x, pose.y, pose.theta)}}
      .dump();
}

std::string detections_scene(const std::vector<PlacedDetection>& detections, double stamp) {
  json spheres = json::array(), matches = json::array(), rejected = json::array();
  for (const PlacedDetection& d : detections) {
    if (d.matched) {
      spheres.push_back(sphere(d.x, d.y, 0.15, type_colour(d.type)));
      matches.push_back(point(d.x, d.y));
      matches.push_back(point(d.landmark_x, d.landmark_y));
    } else {
      spheres.push_back(sphere(d.x, d.y, 0.2, colour(1.0, 0.32, 0.32)));
    }
  }
  json lines = json::array();
  if (!matches.empty()) lines.push_back(line_list(matches, colour(1.0, 1.0, 1.0, 0.8), 0.03));
  return json{{"deletions", json::array()}, {"entities", {entity("detections", stamp, spheres, lines)}}}
      .dump();
}

std::string field_scene(const FieldMap& map) {
  const FieldDimensions& d = map.dimensions();
  const double hl = d.field_length / 2.0, hw = d.field_width / 2.0;
  json points = json::array();
  const auto segment = [&](double x0, double y0, double x1, double y1) {
    points.push_back(point(x0, y0));
    points.push_back(point(x1, y1));
  };
  const auto box = [&](double x0, double y0, double x1, double y1) {
    segment(x0, y0, x1, y0);
    segment(x1, y0, x1, y1);
    segment(x1, y1, x0, y1);
    segment(x0, y1, x0, y0);
  };
  box(-hl, -hw, hl, hw);
  segment(0.0, -hw, 0.0, hw);
  for (const double side : {-1.0, 1.0}) {
    box(side * hl, -d.goal_area_width / 2.0, side * (hl - d.goal_area_length), d.goal_area_width / 2.0);
    box(side * hl, -d.penalty_area_width / 2.0, side * (hl - d.penalty_area_length),
        d.penalty_area_width / 2.0);
  }
  constexpr int kCircleSegments = 48;
  const double r = d.centre_circle_diameter / 2.0;
  for (int k = 0; k < kCircleSegments; ++k) {
    const double a0 = 2.0 * M_PI * k / kCircleSegments, a1 = 2.0 * M_PI * (k + 1) / kCircleSegments;
    segment(r * std::cos(a0), r * std::sin(a0), r * std::cos(a1), r * std::sin(a1));
  }
  json spheres = json::array();
  for (const Landmark& l : map.landmarks())
    spheres.push_back(
        sphere(l.p_world.x(), l.p_world.y(), 0.25, type_colour(std::string(to_string(l.type)))));
  return json{
      {"deletions", json::array()},
      {"entities", {entity("field", 0.0, spheres, json::array({line_list(points, colour(1, 1, 1), 0.05)}))}}}
      .dump();
}

}  // namespace ilm::foxglove
