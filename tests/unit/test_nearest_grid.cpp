// NearestGrid (common/core/src/assignment/nearest_grid.hpp, internal to ilm_core): a cell's candidates must
// hold every landmark a full scan could find nearest, ties included, on the maps the product ships
// and on random ones, and a query it cannot answer must say "scan".
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "assignment/nearest_grid.hpp"  // internal to ilm_core (common/core/src)
#include "ilm/core/model/field_map.hpp"

namespace ilm {
namespace {

using detail::NearestGrid;

struct Points {
  std::vector<double> x, y;
  int size() const { return static_cast<int>(x.size()); }
};

Points landmarks_of(const FieldMap& map) {
  Points p;
  for (const Landmark& l : map.landmarks()) p.x.push_back(l.p_world.x()), p.y.push_back(l.p_world.y());
  return p;
}

double squared_distance(const Points& columns, int c, double px, double py) {
  const double dx = columns.x[c] - px, dy = columns.y[c] - py;  // as the association evaluates it
  return dx * dx + dy * dy;
}

/// Checks one query against a scan: every column at the smallest distance is a candidate, and
/// the candidates are columns in increasing order. Returns false when the grid said "scan".
bool check_query(const NearestGrid& grid, const Points& columns, double px, double py) {
  const std::uint8_t* const candidates = grid.candidates(px, py);
  if (candidates == nullptr) return false;
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < columns.size(); ++c) best = std::min(best, squared_distance(columns, c, px, py));
  for (int k = 0; k < NearestGrid::kSlots; ++k) {
    EXPECT_LT(candidates[k], columns.size());
    if (k > 0) {
      EXPECT_LE(candidates[k - 1], candidates[k]) << "candidates out of order";
    }
  }
  for (int c = 0; c < columns.size(); ++c) {
    if (squared_distance(columns, c, px, py) != best) continue;
    bool listed = false;
    for (int k = 0; k < NearestGrid::kSlots; ++k) listed = listed || candidates[k] == c;
    EXPECT_TRUE(listed) << "nearest column " << c << " missing at (" << px << ", " << py << ")";
  }
  return true;
}

/// Random points over the columns' extent and a little beyond, plus points where columns tie:
/// midpoints of pairs and points along their bisectors (exactly equidistant where the rounding
/// allows, which is where a missing candidate would change the first-of-equals answer).
void check_many(const NearestGrid& grid, const Points& columns, std::mt19937& rng, int& answered,
                int& queries) {
  double min_x = columns.x[0], max_x = min_x, min_y = columns.y[0], max_y = min_y;
  for (int c = 0; c < columns.size(); ++c) {
    min_x = std::min(min_x, columns.x[c]), max_x = std::max(max_x, columns.x[c]);
    min_y = std::min(min_y, columns.y[c]), max_y = std::max(max_y, columns.y[c]);
  }
  std::uniform_real_distribution<double> ux(min_x - 2.0, max_x + 2.0), uy(min_y - 2.0, max_y + 2.0),
      along(-3.0, 3.0);
  std::uniform_int_distribution<int> pick(0, columns.size() - 1);
  for (int q = 0; q < 20000; ++q) {
    double px = ux(rng), py = uy(rng);
    if (q % 2 == 1) {
      const int a = pick(rng), b = pick(rng);
      const double mx = 0.5 * (columns.x[a] + columns.x[b]), my = 0.5 * (columns.y[a] + columns.y[b]);
      const double t = q % 4 == 1 ? 0.0 : along(rng);
      // Perpendicular to a-b through the midpoint: equidistant from a and b.
      px = mx - t * (columns.y[b] - columns.y[a]);
      py = my + t * (columns.x[b] - columns.x[a]);
    }
    ++queries;
    answered += check_query(grid, columns, px, py) ? 1 : 0;
  }
}

TEST(NearestGrid, CandidatesHoldEveryNearestLandmarkOnTheShippedFields) {
  std::mt19937 rng(5);
  for (const FieldMap& map : {FieldMap::from_dimensions(FieldDimensions::adult_size()),
                              FieldMap::from_dimensions(FieldDimensions::kid_size())}) {
    const Points all = landmarks_of(map);
    const NearestGrid grid(all.x.data(), all.y.data(), all.size());
    int answered = 0, queries = 0;
    check_many(grid, all, rng, answered, queries);
    // The grid answers most queries (these reach 2 m beyond the landmarks); the rest is scanned.
    EXPECT_GT(answered, queries * 6 / 10);
    // The same per type (the typed association's grids).
    for (int t = 0; t < kLandmarkTypeCount; ++t) {
      Points of_type;
      for (const Landmark& l : map.landmarks())
        if (static_cast<int>(l.type) == t)
          of_type.x.push_back(l.p_world.x()), of_type.y.push_back(l.p_world.y());
      if (of_type.size() == 0) continue;
      const NearestGrid type_grid(of_type.x.data(), of_type.y.data(), of_type.size());
      int type_answered = 0, type_queries = 0;
      check_many(type_grid, of_type, rng, type_answered, type_queries);
    }
  }
}

TEST(NearestGrid, CandidatesHoldEveryNearestPointOfRandomMaps) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 30; ++trial) {
    // Spread maps and clustered ones (several points within a cell or two: cells overflow).
    std::uniform_int_distribution<int> count(5, 60);
    const double extent = trial % 3 == 0 ? 1.5 : 12.0;
    std::uniform_real_distribution<double> u(-extent, extent);
    Points points;
    const int n = count(rng);
    for (int c = 0; c < n; ++c) points.x.push_back(u(rng)), points.y.push_back(u(rng));
    const NearestGrid grid(points.x.data(), points.y.data(), points.size());
    int answered = 0, queries = 0;
    check_many(grid, points, rng, answered, queries);
    if (extent > 10.0) {
      EXPECT_GT(answered, 0) << "trial " << trial;
    }
  }
}

TEST(NearestGrid, SaysScanWhereItCannotAnswer) {
  const Points spread{{-5.0, 5.0, 0.0, 0.0, 3.0}, {0.0, 0.0, -3.0, 3.0, 1.0}};
  const NearestGrid grid(spread.x.data(), spread.y.data(), spread.size());
  EXPECT_NE(grid.candidates(0.1, 0.2), nullptr);
  // Off the grid (beyond the margin), not finite.
  EXPECT_EQ(grid.candidates(5.0 + NearestGrid::kMargin + 1.0, 0.0), nullptr);
  EXPECT_EQ(grid.candidates(-100.0, -100.0), nullptr);
  EXPECT_EQ(grid.candidates(std::nan(""), 0.0), nullptr);
  EXPECT_EQ(grid.candidates(0.0, std::numeric_limits<double>::infinity()), nullptr);
  // Few columns (a scan is as cheap), none, or not finite: no grid at all.
  const NearestGrid few(spread.x.data(), spread.y.data(), NearestGrid::kSlots);
  EXPECT_EQ(few.candidates(0.1, 0.2), nullptr);
  const NearestGrid none;
  EXPECT_EQ(none.candidates(0.0, 0.0), nullptr);
  Points bad = spread;
  bad.x[2] = std::numeric_limits<double>::infinity();
  const NearestGrid not_finite(bad.x.data(), bad.y.data(), bad.size());
  EXPECT_EQ(not_finite.candidates(0.1, 0.2), nullptr);
  // Many points around one spot: more candidates than slots, so that cell answers "scan".
  Points crowd;
  for (int c = 0; c < 12; ++c) {
    const double a = 2.0 * M_PI * c / 12.0;
    crowd.x.push_back(0.05 * std::cos(a)), crowd.y.push_back(0.05 * std::sin(a));
  }
  const NearestGrid crowded(crowd.x.data(), crowd.y.data(), crowd.size());
  EXPECT_EQ(crowded.candidates(0.0, 0.0), nullptr);
}

}  // namespace
}  // namespace ilm
