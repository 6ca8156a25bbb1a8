#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plot_axes.hpp"

namespace ilm::experiments {
namespace {

using detail::Axes;

Range data_range(const std::vector<Series>& series, bool x_axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : series)
    for (const double v : x_axis ? s.x : s.y)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi - lo < 1e-12) return {lo - 0.5, hi + 0.5};
  // A little headroom so that markers at the extremes stay inside the frame.
  const double pad = x_axis ? 0.0 : 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

void draw_series(cv::Mat& image, const Axes& axes, const Series& s) {
  std::vector<cv::Point2d> points;
  for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k)
    if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) points.push_back(axes.to_px(s.x[k], s.y[k]));
  if (s.connect) detail::draw_polyline(image, points, s.colour, s.thickness, s.dashed);
  if (!s.markers) return;
  for (const auto& p : points)
    cv::circle(image, {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))}, 4, s.colour,
               cv::FILLED, cv::LINE_AA);
}

cv::Mat viridis_of(const cv::Mat& values, const Range& range) {
  cv::Mat bytes(values.rows, values.cols, CV_8UC1);
  for (int r = 0; r < values.rows; ++r)
    for (int c = 0; c < values.cols; ++c) {
      const double v = values.at<double>(r, c);
      const double u = std::isfinite(v) ? (v - range.min) / (range.max - range.min) : 0.0;
      bytes.at<unsigned char>(r, c) =
          static_cast<unsigned char>(std::lround(255.0 * std::clamp(u, 0.0, 1.0)));
    }
  cv::Mat coloured;
  cv::applyColorMap(bytes, coloured, cv::COLORMAP_VIRIDIS);
  for (int r = 0; r < values.rows; ++r)
    for (int c = 0; c < values.cols; ++c)
      if (!std::isfinite(values.at<double>(r, c))) coloured.at<cv::Vec3b>(r, c) = {160, 160, 160};
  return coloured;
}

/// One panel: the cells (nearest-neighbour scaled, y up), the field lines and the marker.
void draw_heat_panel(cv::Mat& image, const cv::Rect& area, const HeatMap& map, const HeatMapGrid& grid,
                     const FieldDimensions& field) {
  const int cols = std::max(map.values.cols, 1), rows = std::max(map.values.rows, 1);
  const double dx = cols > 1 ? (map.x_range.max - map.x_range.min) / (cols - 1) : 1.0;
  const double dy = rows > 1 ? (map.y_range.max - map.y_range.min) / (rows - 1) : 1.0;
  // Cell centres span the ranges, so the drawn extent is half a cell wider on each side.
  const Axes axes{area,
                  {map.x_range.min - dx / 2.0, map.x_range.max + dx / 2.0},
                  {map.y_range.min - dy / 2.0, map.y_range.max + dy / 2.0}};
  cv::Mat coloured = viridis_of(map.values, grid.value_range), flipped, scaled;
  cv::flip(coloured, flipped, 0);  // row 0 is the lowest y, drawn at the bottom
  cv::resize(flipped, scaled, area.size(), 0.0, 0.0, cv::INTER_NEAREST);
  scaled.copyTo(image(area));
  detail::draw_field_lines(image, axes, field, detail::kWhite, 1);
  if (map.marker) {
    const cv::Point m = axes.px(map.marker->x(), map.marker->y());
    cv::drawMarker(image, m, {0, 0, 255}, cv::MARKER_TILTED_CROSS, 14, 3, cv::LINE_AA);
  }
  detail::draw_axes(image, axes, "", "", false);
  detail::put_text(image, map.title, {area.x + area.width / 2, area.y - 8}, 0.55, colour::kBlack, 0);
}

void draw_colour_bar(cv::Mat& image, const cv::Rect& area, const HeatMapGrid& grid) {
  cv::Mat ramp(area.height, 1, CV_64F);
  for (int r = 0; r < area.height; ++r)
    ramp.at<double>(r, 0) = grid.value_range.max -
                            (grid.value_range.max - grid.value_range.min) * r / std::max(area.height - 1, 1);
  cv::Mat coloured = viridis_of(ramp, grid.value_range), scaled;
  cv::resize(coloured, scaled, area.size(), 0.0, 0.0, cv::INTER_NEAREST);
  scaled.copyTo(image(area));
  cv::rectangle(image, area, detail::kAxisGrey, 1);
  const int x = area.x + area.width + 6;
  detail::put_text(image, grid.high_label, {x, area.y + 12}, 0.5, colour::kBlack);
  detail::put_text(image, grid.low_label, {x, area.y + area.height}, 0.5, colour::kBlack);
}

}  // namespace

cv::Mat render_line_plot(const LinePlot& plot) {
  cv::Mat image(plot.height, plot.width, CV_8UC3, detail::kWhite);
  const Axes axes{{90, 50, plot.width - 120, plot.height - 120},
                  plot.x_range ? *plot.x_range : data_range(plot.series, true),
                  plot.y_range ? *plot.y_range : data_range(plot.series, false)};
  detail::draw_axes(image, axes, plot.x_label, plot.y_label);
  // Clip the series to the plot area so out-of-range values do not draw over the labels.
  cv::Mat canvas = image.clone();
  for (const Series& s : plot.series) draw_series(canvas, axes, s);
  canvas(axes.area).copyTo(image(axes.area));
  cv::rectangle(image, axes.area, detail::kAxisGrey, 1);
  std::vector<detail::LegendEntry> legend;
  for (const Series& s : plot.series)
    if (!s.label.empty()) legend.push_back({s.label, s.colour, s.dashed, false, !s.connect});
  detail::draw_legend(image, axes, legend, plot.legend_top_right, plot.legend_left);
  detail::put_text(image, plot.title, {plot.width / 2, 30}, 0.65, colour::kBlack, 0, 2);
  return image;
}

cv::Mat render_heat_map_grid(const HeatMapGrid& grid, const FieldDimensions& field) {
  const int columns = std::max(grid.columns, 1);
  const int rows = (static_cast<int>(grid.panels.size()) + columns - 1) / columns;
  constexpr int kTitle = 50, kLeft = 30, kGapX = 30, kGapY = 60, kBar = 150;
  const int width = kLeft + columns * (grid.panel_width + kGapX) + kBar;
  const int height = kTitle + rows * (grid.panel_height + kGapY) + 10;
  cv::Mat image(height, width, CV_8UC3, detail::kWhite);
  for (std::size_t k = 0; k < grid.panels.size(); ++k) {
    const int r = static_cast<int>(k) / columns, c = static_cast<int>(k) % columns;
    const cv::Rect area(kLeft + c * (grid.panel_width + kGapX), kTitle + 30 + r * (grid.panel_height + kGapY),
                        grid.panel_width, grid.panel_height);
    draw_heat_panel(image, area, grid.panels[k], grid, field);
  }
  draw_colour_bar(image, {width - kBar + 10, kTitle + 30, 24, std::max(grid.panel_height, 60)}, grid);
  detail::put_text(image, grid.title, {width / 2, 32}, 0.7, colour::kBlack, 0, 2);
  return image;
}

bool save_png(const cv::Mat& image, const std::string& path) {
  try {
    return cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace ilm::experiments
