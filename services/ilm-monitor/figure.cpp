#include "figure.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace ilm {
namespace {

constexpr double kPixelsPerMetre = 80.0;
constexpr double kMarginMetres = 1.0;

struct Canvas {
  cv::Mat image;
  double half_length, half_width;
  cv::Point px(double x, double y) const {
    // World x to the right, y up (image rows grow downwards).
    return {static_cast<int>(std::lround((x + half_length + kMarginMetres) * kPixelsPerMetre)),
            static_cast<int>(std::lround((half_width + kMarginMetres - y) * kPixelsPerMetre))};
  }
  void line(double x0, double y0, double x1, double y1, const cv::Scalar& c) {
    cv::line(image, px(x0, y0), px(x1, y1), c, 2, cv::LINE_AA);
  }
  void rect(double x0, double y0, double x1, double y1, const cv::Scalar& c) {
    cv::rectangle(image, px(x0, y0), px(x1, y1), c, 2, cv::LINE_AA);
  }
  template <class Points>
  void path(const Points& points, const cv::Scalar& c) {
    std::vector<cv::Point> polyline;
    polyline.reserve(points.size());
    for (const Pose2& p : points) polyline.push_back(px(p.x, p.y));
    if (polyline.size() > 1) cv::polylines(image, polyline, false, c, 2, cv::LINE_AA);
  }
};

void draw_field(Canvas& c, const FieldDimensions& d) {
  const cv::Scalar white(255, 255, 255);
  const double hl = d.field_length / 2.0, hw = d.field_width / 2.0;
  c.rect(-hl, -hw, hl, hw, white);
  c.line(0.0, -hw, 0.0, hw, white);
  cv::circle(c.image, c.px(0.0, 0.0),
             static_cast<int>(std::lround(d.centre_circle_diameter / 2.0 * kPixelsPerMetre)), white, 2,
             cv::LINE_AA);
  for (const double side : {-1.0, 1.0}) {
    c.rect(side * hl, -d.goal_area_width / 2.0, side * (hl - d.goal_area_length), d.goal_area_width / 2.0,
           white);
    c.rect(side * hl, -d.penalty_area_width / 2.0, side * (hl - d.penalty_area_length),
           d.penalty_area_width / 2.0, white);
    cv::circle(c.image, c.px(side * (hl - d.penalty_mark_distance), 0.0), 4, white, cv::FILLED, cv::LINE_AA);
    for (const double post : {-1.0, 1.0})
      cv::circle(c.image, c.px(side * hl, post * d.goal_width / 2.0), 6, white, cv::FILLED, cv::LINE_AA);
  }
}

template <class Map>
std::vector<Pose2> values(const Map& by_stamp) {
  std::vector<Pose2> out;
  out.reserve(by_stamp.size());
  for (const auto& entry : by_stamp) out.push_back(entry.second);
  return out;
}

}  // namespace

std::vector<Pose2> dead_reckoning(const MonitorSnapshot& snapshot) {
  const auto& truth = snapshot.stats.truth();
  if (truth.empty()) return {};
  auto odometry = snapshot.odometry;
  std::stable_sort(odometry.begin(), odometry.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  double t = static_cast<double>(truth.begin()->first) / 1000.0;
  Pose2 pose = truth.begin()->second;
  std::vector<Pose2> out{pose};
  for (const auto& [stamp, u] : odometry) {
    const double dt = stamp - t;
    if (dt <= 0.0) continue;  // before the start pose, or a duplicate stamp
    // Gaps (a restarted simulator) would integrate one sample over seconds: skip across them.
    if (dt < 0.5) {
      const double c = std::cos(pose.theta), s = std::sin(pose.theta);
      pose.x += (c * u.v_forward - s * u.v_side) * dt;
      pose.y += (s * u.v_forward + c * u.v_side) * dt;
      pose.theta += u.yaw_rate * dt;
      out.push_back(pose);
    }
    t = stamp;
  }
  return out;
}

bool write_trajectory_figure(const std::string& path, const FieldDimensions& field,
                             const MonitorSnapshot& snapshot) {
  Canvas c;
  c.half_length = field.field_length / 2.0;
  c.half_width = field.field_width / 2.0;
  const int width = static_cast<int>(std::lround((field.field_length + 2 * kMarginMetres) * kPixelsPerMetre));
  const int height = static_cast<int>(std::lround((field.field_width + 2 * kMarginMetres) * kPixelsPerMetre));
  c.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(40, 110, 40));  // BGR: field green
  draw_field(c, field);
  const cv::Scalar truth_colour(0, 0, 0), fused_colour(0, 0, 230), odometry_colour(230, 160, 0);
  c.path(dead_reckoning(snapshot), odometry_colour);
  c.path(values(snapshot.stats.truth()), truth_colour);
  c.path(values(snapshot.stats.fused()), fused_colour);

  // Legend, top left over the margin's corner.
  const std::vector<std::pair<std::string, cv::Scalar>> legend{{"ground truth", truth_colour},
                                                               {"fused (ILM + odometry)", fused_colour},
                                                               {"odometry only", odometry_colour}};
  cv::rectangle(c.image, {10, 10}, {330, 20 + 28 * static_cast<int>(legend.size())},
                cv::Scalar(235, 235, 235), cv::FILLED);
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const int y = 32 + 28 * static_cast<int>(i);
    cv::line(c.image, {20, y - 6}, {60, y - 6}, legend[i].second, 3, cv::LINE_AA);
    cv::putText(c.image, legend[i].first, {70, y}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  try {
    return cv::imwrite(path, c.image);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace ilm
