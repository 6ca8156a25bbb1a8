#pragma once
// Figures of ilm-experiments, drawn with OpenCV alone: line plots with axes, ticks, labels and a
// legend; heat maps in viridis (cv::COLORMAP_VIRIDIS, as the paper's "ILM vs ICP" heat maps: dark
// purple = correct matching, bright yellow = wrong) with a colour bar; trajectories on the field.
// Every figure has a fixed pixel size so that tests can check it.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ilm/core/model/field_map.hpp"

namespace ilm::experiments {

/// BGR colours shared by all figures. The paper draws ILM in blue and ICP in red, the IMU-only
/// trajectory in black.
namespace colour {
inline const cv::Scalar kIlm{190, 80, 20};
inline const cv::Scalar kIcp{40, 40, 215};
inline const cv::Scalar kBlack{0, 0, 0};
inline const cv::Scalar kGreen{60, 150, 40};
inline const cv::Scalar kOrange{20, 130, 240};
inline const cv::Scalar kGrey{150, 150, 150};
/// A lighter or darker shade of `base` (factor < 1 lightens towards white).
cv::Scalar shade(const cv::Scalar& base, double factor);
}  // namespace colour

struct Range {
  double min = 0.0;
  double max = 1.0;
};

struct Series {
  std::string label;
  std::vector<double> x, y;
  cv::Scalar colour = colour::kBlack;
  bool dashed = false;
  bool markers = true;
  bool connect = true;  ///< false: markers only
  int thickness = 2;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::optional<Range> x_range = std::nullopt;  ///< the data's extent when unset
  std::optional<Range> y_range = std::nullopt;
  bool legend_top_right = true;  ///< else bottom right
  bool legend_left = false;      ///< at the left edge instead of the right
  int width = 900, height = 600;
};

cv::Mat render_line_plot(const LinePlot& plot);

/// One heat-map panel. values(r, c) is the cell at x = x_range.min + c * dx, y = y_range.min + r * dy
/// (row 0 is the lowest y; drawn with y upwards). NaN cells are drawn grey.
struct HeatMap {
  std::string title;
  cv::Mat values;  ///< CV_64F
  Range x_range, y_range;
  std::optional<Eigen::Vector2d> marker;  ///< a red cross, e.g. the true position
};

/// Panels in a grid (row-major, `columns` per row) under one title, with a viridis colour bar for
/// `value_range` whose ends are labelled `low_label` and `high_label`; the field lines of `field`
/// are drawn over each panel.
struct HeatMapGrid {
  std::string title;
  std::vector<HeatMap> panels;
  int columns = 4;
  Range value_range;
  std::string low_label, high_label;
  int panel_width = 420, panel_height = 290;
};

cv::Mat render_heat_map_grid(const HeatMapGrid& grid, const FieldDimensions& field);

struct FieldTrack {
  std::string label;
  std::vector<Eigen::Vector2d> points;  ///< [m] world frame
  cv::Scalar colour = colour::kBlack;
  bool dashed = false;
  int thickness = 2;
};

/// Tracks on a drawing of the field (metres on both axes, equal scale), 1100 x 800 pixels.
cv::Mat render_field_tracks(const FieldDimensions& field, const std::vector<FieldTrack>& tracks,
                            const std::string& title);

/// Writes a PNG; false when OpenCV cannot.
bool save_png(const cv::Mat& image, const std::string& path);

}  // namespace ilm::experiments
