#pragma once
// Internal: which landmarks can be the nearest to a point, looked up instead of found by a scan.
// The association asks "which landmark is nearest to this observation" (each row's cheapest
// column, where the assignment starts; paper, "Data Association") and "is this landmark strictly
// the nearest" (the fixed-point checks) many times per frame. A scan compares every landmark of
// the map (31 on an AdultSize field, for each of up to 12 observations); on a grid of small square
// cells over the field, the landmarks that can be nearest to some point of a cell are a few, so
// a query compares kSlots of them. The answers are exact: the scan's own comparisons on a subset
// that holds every landmark the scan could pick.

#include <cstdint>
#include <vector>

namespace ilm::detail {

class NearestGrid {
 public:
  /// Candidate columns per cell. Four fit almost every cell of a field's landmarks at kCellSize;
  /// a cell needing more, like a point off the grid, answers "scan".
  static constexpr int kSlots = 4;
  static constexpr double kCellSize = 0.5;  ///< [m]
  static constexpr double kMargin = 1.5;    ///< [m] grid extent beyond the outermost landmarks

  NearestGrid() = default;  ///< no grid: every query answers "scan"
  /// The grid over `count` columns at (x[c], y[c]). No grid for more than 255 columns (the slots are
  /// bytes) or a map too large for a grid of at most kMaxCells cells.
  NearestGrid(const double* x, const double* y, int count);

  /// The candidates for point (px, py): kSlots column indices in increasing order (the last one
  /// repeated to fill the slots), among them every column at the smallest distance from the point
  /// as (x - px)^2 + (y - py)^2 evaluates it, ties included. nullptr when the point is off the
  /// grid (or not finite) or its cell has more candidates: then the caller scans every column.
  const std::uint8_t* candidates(double px, double py) const {
    const double fx = (px - x0_) * inverse_cell_, fy = (py - y0_) * inverse_cell_;
    // One branch for the four tests (`&&` would make each its own); false for NaN.
    const unsigned inside = static_cast<unsigned>(fx >= 0.0) & static_cast<unsigned>(fx < columns_) &
                            static_cast<unsigned>(fy >= 0.0) & static_cast<unsigned>(fy < rows_);
    if (!inside) return nullptr;
    const std::size_t cell =
        static_cast<std::size_t>(fy) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(fx);
    const std::uint8_t* const slots = slots_.data() + cell * kSlots;
    return slots[0] == kOverflow ? nullptr : slots;
  }

 private:
  static constexpr std::uint8_t kOverflow = 255;
  static constexpr int kMaxCells = 1 << 16;

  double x0_ = 0.0, y0_ = 0.0, inverse_cell_ = 0.0;
  int columns_ = 0, rows_ = 0;  // grid cells along x and y (0: no grid)
  std::vector<std::uint8_t> slots_;
};

}  // namespace ilm::detail
