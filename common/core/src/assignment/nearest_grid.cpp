#include "assignment/nearest_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ilm::detail {
namespace {

/// Squared distance from (x, y) to the nearest and to the farthest point of the box.
double nearest_sq(double x, double y, double x0, double x1, double y0, double y1) {
  const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
  return dx * dx + dy * dy;
}
double farthest_sq(double x, double y, double x0, double x1, double y0, double y1) {
  const double dx = std::max(std::abs(x - x0), std::abs(x - x1)),
               dy = std::max(std::abs(y - y0), std::abs(y - y1));
  return dx * dx + dy * dy;
}

}  // namespace

NearestGrid::NearestGrid(const double* x, const double* y, int count) {
  // A few columns are scanned as fast as kSlots candidates are compared: no grid (nor its memory,
  // which a cold cache reads from farther away than the columns).
  if (count <= kSlots || count >= kOverflow) return;
  double min_x = x[0], max_x = x[0], min_y = y[0], max_y = y[0];
  for (int c = 0; c < count; ++c) {
    if (!std::isfinite(x[c]) || !std::isfinite(y[c])) return;
    min_x = std::min(min_x, x[c]), max_x = std::max(max_x, x[c]);
    min_y = std::min(min_y, y[c]), max_y = std::max(max_y, y[c]);
  }
  const double columns = std::ceil((max_x - min_x + 2.0 * kMargin) / kCellSize);
  const double rows = std::ceil((max_y - min_y + 2.0 * kMargin) / kCellSize);
  if (!(columns * rows <= kMaxCells)) return;
  x0_ = min_x - kMargin;
  y0_ = min_y - kMargin;
  inverse_cell_ = 1.0 / kCellSize;
  columns_ = static_cast<int>(columns);
  rows_ = static_cast<int>(rows);
  slots_.assign(static_cast<std::size_t>(columns_) * rows_ * kSlots, kOverflow);
  // candidates() puts a point in the cell its rounded (p - origin) / size falls in: widen each
  // cell by a hundredth of its size, far more than that rounding (about 1e-15 m here).
  const double pad = 0.01 * kCellSize;
  std::uint8_t found[kSlots];
  for (int cy = 0; cy < rows_; ++cy)
    for (int cx = 0; cx < columns_; ++cx) {
      const double x0 = x0_ + cx * kCellSize - pad, x1 = x0_ + (cx + 1) * kCellSize + pad;
      const double y0 = y0_ + cy * kCellSize - pad, y1 = y0_ + (cy + 1) * kCellSize + pad;
      // Every point of the cell is within `reach` of some column, so a column farther than that
      // from the whole cell is nearest to none of its points. The slack keeps every column whose
      // rounded distance can tie or beat the nearest one's (rounding is about 1e-16 relative).
      double reach_sq = std::numeric_limits<double>::infinity();
      for (int c = 0; c < count; ++c) reach_sq = std::min(reach_sq, farthest_sq(x[c], y[c], x0, x1, y0, y1));
      reach_sq = reach_sq * (1.0 + 1e-6) + 1e-12;
      int n = 0;
      for (int c = 0; c < count && n <= kSlots; ++c)
        if (nearest_sq(x[c], y[c], x0, x1, y0, y1) <= reach_sq) {
          if (n < kSlots) found[n] = static_cast<std::uint8_t>(c);
          ++n;
        }
      if (n > kSlots) continue;  // stays kOverflow: queries in this cell scan
      std::uint8_t* const slots = slots_.data() + (static_cast<std::size_t>(cy) * columns_ + cx) * kSlots;
      for (int k = 0; k < kSlots; ++k) slots[k] = found[std::min(k, n - 1)];
    }
}

}  // namespace ilm::detail
