#include "plot_axes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace ilm::experiments {

cv::Scalar colour::shade(const cv::Scalar& base, double factor) {
  cv::Scalar out;
  for (int k = 0; k < 3; ++k)
    out[k] = factor < 1.0 ? 255.0 - (255.0 - base[k]) * factor : std::min(255.0, base[k] / factor);
  return out;
}

namespace detail {

std::vector<double> nice_ticks(const Range& range, int target) {
  const double span = range.max - range.min;
  if (!(span > 0.0)) return {range.min};
  const double raw = span / std::max(target, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(range.min / step - 1e-9) * step; t <= range.max + 1e-9 * span; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::string tick_label(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", std::clamp(decimals, 0, 6), value);
  return text;
}

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour,
              int align, int thickness) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  if (align == 0) at.x -= size.width / 2;
  if (align > 0) at.x -= size.width;
  cv::putText(image, text, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

void put_vertical_text(cv::Mat& image, const std::string& text, cv::Point centre, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat strip(size.height + baseline + 4, size.width + 4, image.type(), kWhite);
  cv::putText(strip, text, {2, size.height + 1}, kFont, scale, colour::kBlack, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect target(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols, rotated.rows);
  target &= cv::Rect(0, 0, image.cols, image.rows);
  rotated(cv::Rect(0, 0, target.width, target.height)).copyTo(image(target));
}

void draw_axes(cv::Mat& image, const Axes& axes, const std::string& x_label, const std::string& y_label,
               bool grid) {
  const std::vector<double> x_ticks = nice_ticks(axes.x, 8), y_ticks = nice_ticks(axes.y, 6);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  const int left = axes.area.x, right = axes.area.x + axes.area.width;
  const int top = axes.area.y, bottom = axes.area.y + axes.area.height;
  for (const double t : x_ticks) {
    const int u = axes.px(t, axes.y.min).x;
    if (grid) cv::line(image, {u, top}, {u, bottom}, kGridGrey, 1);
    cv::line(image, {u, bottom}, {u, bottom + 5}, kAxisGrey, 1);
    put_text(image, tick_label(t, x_step), {u, bottom + 22}, 0.45, colour::kBlack, 0);
  }
  for (const double t : y_ticks) {
    const int v = axes.px(axes.x.min, t).y;
    if (grid) cv::line(image, {left, v}, {right, v}, kGridGrey, 1);
    cv::line(image, {left - 5, v}, {left, v}, kAxisGrey, 1);
    put_text(image, tick_label(t, y_step), {left - 8, v + 5}, 0.45, colour::kBlack, 1);
  }
  cv::rectangle(image, axes.area, kAxisGrey, 1);
  if (!x_label.empty()) put_text(image, x_label, {(left + right) / 2, bottom + 48}, 0.55, colour::kBlack, 0);
  if (!y_label.empty())
    put_vertical_text(image, y_label, {std::max(left - 62, 12), (top + bottom) / 2}, 0.55);
}

void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& colour,
                   int thickness, bool dashed) {
  const auto to_int = [](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  };
  if (!dashed) {
    std::vector<cv::Point> line;
    line.reserve(points.size());
    for (const auto& p : points) line.push_back(to_int(p));
    if (line.size() > 1) cv::polylines(image, line, false, colour, thickness, cv::LINE_AA);
    return;
  }
  constexpr double kDash = 10.0, kGap = 7.0;  // [px]
  double phase = 0.0;                         // distance walked within the current dash + gap
  for (std::size_t k = 1; k < points.size(); ++k) {
    const cv::Point2d a = points[k - 1], d = points[k] - points[k - 1];
    const double length = std::hypot(d.x, d.y);
    double s = 0.0;
    while (s < length) {
      const bool drawing = phase < kDash;
      const double step = std::min(length - s, drawing ? kDash - phase : kDash + kGap - phase);
      if (drawing && length > 0.0)
        cv::line(image, to_int(a + d * (s / length)), to_int(a + d * ((s + step) / length)), colour,
                 thickness, cv::LINE_AA);
      s += step;
      phase = std::fmod(phase + step, kDash + kGap);
    }
  }
}

void draw_legend(cv::Mat& image, const Axes& axes, const std::vector<LegendEntry>& entries, bool top,
                 bool left) {
  if (entries.empty()) return;
  int width = 0, baseline = 0;
  for (const auto& e : entries)
    width = std::max(width, cv::getTextSize(e.label, kFont, 0.5, 1, &baseline).width);
  const int row = 24, box_w = width + 70, box_h = row * static_cast<int>(entries.size()) + 10;
  const int x0 = left ? axes.area.x + 10 : axes.area.x + axes.area.width - box_w - 10;
  const int y0 = top ? axes.area.y + 10 : axes.area.y + axes.area.height - box_h - 10;
  cv::rectangle(image, {x0, y0, box_w, box_h}, kWhite, cv::FILLED);
  cv::rectangle(image, {x0, y0, box_w, box_h}, kAxisGrey, 1);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const int y = y0 + 20 + row * static_cast<int>(k);
    const LegendEntry& e = entries[k];
    if (e.filled_box)
      cv::rectangle(image, {x0 + 12, y - 12, 36, 14}, e.colour, cv::FILLED);
    else if (e.marker_only)
      cv::circle(image, {x0 + 30, y - 5}, 5, e.colour, cv::FILLED, cv::LINE_AA);
    else
      draw_polyline(image, {{x0 + 10.0, y - 5.0}, {x0 + 50.0, y - 5.0}}, e.colour, 2, e.dashed);
    put_text(image, e.label, {x0 + 60, y}, 0.5, colour::kBlack);
  }
}

void draw_field_lines(cv::Mat& image, const Axes& axes, const FieldDimensions& d, const cv::Scalar& colour,
                      int thickness) {
  const double hl = d.field_length / 2.0, hw = d.field_width / 2.0;
  const auto rect = [&](double x0, double y0, double x1, double y1) {
    cv::rectangle(image, axes.px(x0, y0), axes.px(x1, y1), colour, thickness, cv::LINE_AA);
  };
  rect(-hl, -hw, hl, hw);
  cv::line(image, axes.px(0.0, -hw), axes.px(0.0, hw), colour, thickness, cv::LINE_AA);
  const double px_per_m = axes.area.width / (axes.x.max - axes.x.min);
  cv::circle(image, axes.px(0.0, 0.0),
             static_cast<int>(std::lround(d.centre_circle_diameter / 2.0 * px_per_m)), colour, thickness,
             cv::LINE_AA);
  for (const double side : {-1.0, 1.0}) {
    rect(side * hl, -d.goal_area_width / 2.0, side * (hl - d.goal_area_length), d.goal_area_width / 2.0);
    rect(side * hl, -d.penalty_area_width / 2.0, side * (hl - d.penalty_area_length),
         d.penalty_area_width / 2.0);
    cv::circle(image, axes.px(side * (hl - d.penalty_mark_distance), 0.0), thickness + 1, colour, cv::FILLED);
    for (const double post : {-1.0, 1.0})
      cv::circle(image, axes.px(side * hl, post * d.goal_width / 2.0), thickness + 2, colour, cv::FILLED);
  }
  cv::circle(image, axes.px(0.0, 0.0), thickness + 1, colour, cv::FILLED);
}

}  // namespace detail
}  // namespace ilm::experiments
