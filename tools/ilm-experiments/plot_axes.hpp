#pragma once
// Drawing primitives shared by the figures of plot.cpp and plot_field.cpp: a data-to-pixel
// mapping with ticks and labels, text (also rotated), dashed polylines, the field's lines.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "ilm/core/model/field_map.hpp"
#include "plot.hpp"

namespace ilm::experiments::detail {

inline const cv::Scalar kWhite{255, 255, 255};
inline const cv::Scalar kAxisGrey{90, 90, 90};
inline const cv::Scalar kGridGrey{225, 225, 225};
inline constexpr int kFont = 0;  // cv::FONT_HERSHEY_SIMPLEX

/// The plot area of a figure and the data range it shows.
struct Axes {
  cv::Rect area;  ///< pixels
  Range x, y;     ///< data

  cv::Point2d to_px(double xv, double yv) const {
    const double u = (xv - x.min) / (x.max - x.min), v = (yv - y.min) / (y.max - y.min);
    return {area.x + u * area.width, area.y + (1.0 - v) * area.height};
  }
  cv::Point px(double xv, double yv) const {
    const cv::Point2d p = to_px(xv, yv);
    return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
  }
};

/// Tick positions at a 1-2-5 step covering the range with about `target` ticks.
std::vector<double> nice_ticks(const Range& range, int target);
/// Text for a tick value with as few digits as the step needs.
std::string tick_label(double value, double step);

/// Text with its anchor: align -1 = left, 0 = centred, 1 = right of `at` (baseline at at.y).
void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour,
              int align = -1, int thickness = 1);
/// Text rotated 90 degrees counter-clockwise, centred on `centre` (for y-axis labels).
void put_vertical_text(cv::Mat& image, const std::string& text, cv::Point centre, double scale);

/// Frame, grid lines, ticks and axis labels of `axes` on a white figure.
void draw_axes(cv::Mat& image, const Axes& axes, const std::string& x_label, const std::string& y_label,
               bool grid = true);

/// A polyline, solid or dashed (dashes follow the path length).
void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& colour,
                   int thickness, bool dashed);

/// Legend box at the top-right (or bottom-right) corner of the axes area.
struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  bool dashed = false;
  bool filled_box = false;   ///< a colour swatch instead of a line sample
  bool marker_only = false;  ///< a dot instead of a line sample
};
void draw_legend(cv::Mat& image, const Axes& axes, const std::vector<LegendEntry>& entries, bool top = true,
                 bool left = false);

/// The field markings (outline, halfway line, centre circle, goal and penalty areas, marks).
void draw_field_lines(cv::Mat& image, const Axes& axes, const FieldDimensions& field,
                      const cv::Scalar& colour, int thickness);

}  // namespace ilm::experiments::detail
