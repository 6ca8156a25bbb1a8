#include "figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dead_reckoning.hpp"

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

bool write_png(const std::string& path, const cv::Mat& image) {
  try {
    return cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    return false;
  }
}

template <class Map>
std::vector<Pose2> values(const Map& by_stamp) {
  std::vector<Pose2> out;
  out.reserve(by_stamp.size());
  for (const auto& entry : by_stamp) out.push_back(entry.second);
  return out;
}

using Legend = std::vector<std::pair<std::string, cv::Scalar>>;

/// Legend, top left over the margin's corner; `dots` marks entries drawn as dots, not lines.
void draw_legend(cv::Mat& image, const Legend& legend, const std::vector<bool>& dots = {}) {
  int text_width = 0;
  for (const auto& entry : legend) {
    int baseline = 0;
    text_width =
        std::max(text_width, cv::getTextSize(entry.first, cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &baseline).width);
  }
  const int width = 70 + text_width + 10;
  // A light box, slightly translucent: tracks under it stay visible.
  const cv::Rect box(10, 10, std::min(std::max(320, width), image.cols - 10),
                     std::min(10 + 28 * static_cast<int>(legend.size()), image.rows - 10));
  cv::Mat under = image(box);
  cv::addWeighted(cv::Mat(box.size(), image.type(), cv::Scalar(235, 235, 235)), 0.8, under, 0.2, 0.0, under);
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const int y = 32 + 28 * static_cast<int>(i);
    if (i < dots.size() && dots[i])
      for (const int x : {24, 40, 56})
        cv::circle(image, {x, y - 6}, 4, legend[i].second, cv::FILLED, cv::LINE_AA);
    else
      cv::line(image, {20, y - 6}, {60, y - 6}, legend[i].second, 3, cv::LINE_AA);
    cv::putText(image, legend[i].first, {70, y}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
}

/// BGR colours, one per robot (cycled): none close to the field's green, its white lines or the
/// odometry track's grey.
const std::vector<cv::Scalar>& robot_colours() {
  static const std::vector<cv::Scalar> colours{{40, 40, 220}, {0, 215, 255}, {200, 60, 200}, {220, 120, 0},
                                               {0, 130, 255}, {30, 30, 30},  {255, 255, 0},  {120, 0, 120}};
  return colours;
}

/// With a team: every robot's true track (line) and team/pose track (dots) in its own colour, and
/// the monitored robot's odometry-only dead reckoning.
void draw_team(Canvas& c, const MonitorSnapshot& snapshot, const std::string& monitored) {
  const cv::Scalar odometry_colour(150, 150, 150);
  c.path(dead_reckoning(snapshot), odometry_colour);
  Legend legend;
  std::vector<bool> dots;
  std::size_t k = 0;
  for (const auto& [robot, track] : snapshot.team_robots) {
    const cv::Scalar colour = robot_colours()[k++ % robot_colours().size()];
    c.path(track.truth_track, colour);
    for (const auto& [stamp, pose] : track.team_track)
      cv::circle(c.image, c.px(pose.x, pose.y), 3, colour, cv::FILLED, cv::LINE_AA);
    char rmse[64];
    std::snprintf(rmse, sizeof rmse, ", RMSE %.2f m", track.accuracy.position_rmse());
    legend.push_back({robot + " ground truth", colour});
    dots.push_back(false);
    legend.push_back({robot + " team/pose" + (track.accuracy.count() ? rmse : ""), colour});
    dots.push_back(true);
  }
  legend.push_back({monitored + " odometry only", odometry_colour});
  dots.push_back(false);
  draw_legend(c.image, legend, dots);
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
    if (dead_reckon(pose, u, dt)) out.push_back(pose);
    t = stamp;
  }
  return out;
}

bool write_trajectory_figure(const std::string& path, const FieldDimensions& field,
                             const MonitorSnapshot& snapshot, const std::string& monitored) {
  Canvas c;
  c.half_length = field.field_length / 2.0;
  c.half_width = field.field_width / 2.0;
  const int width = static_cast<int>(std::lround((field.field_length + 2 * kMarginMetres) * kPixelsPerMetre));
  const int height = static_cast<int>(std::lround((field.field_width + 2 * kMarginMetres) * kPixelsPerMetre));
  c.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(40, 110, 40));  // BGR: field green
  draw_field(c, field);
  if (!snapshot.team_robots.empty()) {
    draw_team(c, snapshot, monitored);
    return write_png(path, c.image);
  }
  const cv::Scalar truth_colour(0, 0, 0), fused_colour(0, 0, 230), odometry_colour(230, 160, 0);
  c.path(dead_reckoning(snapshot), odometry_colour);
  c.path(values(snapshot.stats.truth()), truth_colour);
  c.path(values(snapshot.stats.fused()), fused_colour);

  draw_legend(c.image, {{"ground truth", truth_colour},
                        {"fused (ILM + odometry)", fused_colour},
                        {"odometry only", odometry_colour}});
  return write_png(path, c.image);
}

}  // namespace ilm
