// Trajectories on the field (paper, "Simulation", Fig. "sim_ILM_vs_imu"): equal scale on both axes,
// the field's markings in grey, one polyline per track, a legend.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "plot.hpp"
#include "plot_axes.hpp"

namespace ilm::experiments {

cv::Mat render_field_tracks(const FieldDimensions& field, const std::vector<FieldTrack>& tracks,
                            const std::string& title) {
  constexpr int kWidth = 1100, kHeight = 800;
  cv::Mat image(kHeight, kWidth, CV_8UC3, detail::kWhite);
  const double margin = 1.0;  // [m] around the field, so a drifting track stays visible near the lines
  const Range x{-field.field_length / 2.0 - margin, field.field_length / 2.0 + margin};
  Range y{-field.field_width / 2.0 - margin, field.field_width / 2.0 + margin};
  // Equal scale: fit the x extent in the width and centre the matching y extent.
  const int area_width = kWidth - 140;
  const double px_per_m = area_width / (x.max - x.min);
  const int area_height = std::min(kHeight - 130, static_cast<int>(std::lround((y.max - y.min) * px_per_m)));
  const double shown_height_m = area_height / px_per_m;
  y = {-shown_height_m / 2.0, shown_height_m / 2.0};
  const detail::Axes axes{{90, 60, area_width, area_height}, x, y};
  detail::draw_axes(image, axes, "x [m]", "y [m]");
  detail::draw_field_lines(image, axes, field, colour::kGrey, 2);

  // Tracks are drawn on a copy and only the plot area is taken back: a drifting odometry track
  // must not run over the title and labels.
  cv::Mat canvas = image.clone();
  std::vector<detail::LegendEntry> legend;
  for (const FieldTrack& t : tracks) {
    std::vector<cv::Point2d> points;
    points.reserve(t.points.size());
    for (const auto& p : t.points) points.push_back(axes.to_px(p.x(), p.y()));
    detail::draw_polyline(canvas, points, t.colour, t.thickness, t.dashed);
    legend.push_back({t.label, t.colour, t.dashed});
  }
  canvas(axes.area).copyTo(image(axes.area));
  cv::rectangle(image, axes.area, detail::kAxisGrey, 1);
  detail::draw_legend(image, axes, legend, true);
  detail::put_text(image, title, {kWidth / 2, 35}, 0.7, colour::kBlack, 0, 2);
  return image;
}

}  // namespace ilm::experiments
