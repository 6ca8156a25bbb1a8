// The association step's shortcuts (common/core/src/assignment/association.hpp, internal to ilm_core),
// checked against the association they stand in for on random frames: observations scattered around map
// landmarks, several per type, so that the typed assignment often has to give an observation
// another than its nearest landmark of its type.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "assignment/association.hpp"  // internal to ilm_core (common/core/src)
#include "ilm/core/assignment/assignment.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

using test::adult_map;

struct Frame {
  std::vector<Eigen::Vector2d> p_world;
  std::vector<LandmarkType> types;
};

/// 4-12 observations, each within `spread` of a random map landmark, of that landmark's type
/// (or, one in ten, of another type).
Frame random_frame(std::mt19937& rng, double spread) {
  const auto& landmarks = adult_map().landmarks();
  std::uniform_int_distribution<int> count(4, 12), pick(0, static_cast<int>(landmarks.size()) - 1),
      type(0, kLandmarkTypeCount - 1);
  std::uniform_real_distribution<double> offset(-spread, spread), unit(0.0, 1.0);
  Frame f;
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    const Landmark& l = landmarks[pick(rng)];
    f.p_world.push_back(l.p_world + Eigen::Vector2d(offset(rng), offset(rng)));
    f.types.push_back(unit(rng) < 0.1 ? static_cast<LandmarkType>(type(rng)) : l.type);
  }
  return f;
}

// is_typeless_optimum(typed matching) must say whether the type-agnostic assignment at these
// positions is that matching, both when the caller knows nothing and when keeps_matching() has
// shown every observation strictly nearest its landmark of its type (the solver's common case,
// where a larger clear radius spares the scan). Random positions make ties (where it may say
// false) measure-zero.
TEST(Association, TypelessOptimumTestAgreesWithTheTypelessAssignment) {
  detail::Associator associator(adult_map(), 16);
  std::mt19937 rng(21);
  int checked = 0, optimal = 0, shown_nearest = 0, not_nearest_of_type = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Frame f = random_frame(rng, trial % 2 == 0 ? 0.4 : 1.2);
    const int n = static_cast<int>(f.p_world.size());
    associator.set_frame_types(f.types.data(), n);
    std::vector<int> typed(n), typeless(n);
    associator.associate(f.p_world.data(), n, Association::OptimalAssignment, MatchingMode::Separate,
                         AssignmentMethod::JonkerVolgenantCrouse, 0.0, typed.data());
    bool all_matched = true;
    for (int l : typed) all_matched = all_matched && l >= 0;
    if (!all_matched) continue;
    associator.associate(f.p_world.data(), n, Association::OptimalAssignment, MatchingMode::Identical,
                         AssignmentMethod::JonkerVolgenantCrouse, 0.0, typeless.data());
    const bool truth = typed == typeless;
    const bool nearest =
        associator.keeps_matching(f.p_world.data(), n, Association::OptimalAssignment, MatchingMode::Separate,
                                  AssignmentMethod::JonkerVolgenantCrouse, 0.0, typed.data());
    EXPECT_EQ(associator.is_typeless_optimum(f.p_world.data(), n, typed.data(), false), truth)
        << "trial " << trial;
    if (nearest) {
      EXPECT_EQ(associator.is_typeless_optimum(f.p_world.data(), n, typed.data(), true), truth)
          << "trial " << trial;
    }
    ++checked;
    optimal += truth ? 1 : 0;
    shown_nearest += nearest ? 1 : 0;
    not_nearest_of_type += nearest ? 0 : 1;
  }
  // The sample has both answers and both kinds of caller.
  EXPECT_GT(checked, 2000);
  EXPECT_GT(optimal, checked / 20);
  EXPECT_LT(optimal, checked - checked / 10);
  EXPECT_GT(shown_nearest, checked / 10);
  EXPECT_GT(not_nearest_of_type, checked / 10);
}

/// The association as the solver computed it before the nearest-landmark grid: every distance in
/// a matrix per type (or one for all), solved by LinearAssignment::solve_squared, or scanned for
/// each observation's nearest landmark (ICP).
std::vector<int> full_matrix_association(const Frame& f, Association association, MatchingMode mode) {
  const auto& landmarks = adult_map().landmarks();
  const int n = static_cast<int>(f.p_world.size());
  std::vector<int> out(n, -1);
  LinearAssignment solver(n, static_cast<int>(landmarks.size()));
  for (int t = -1; t < kLandmarkTypeCount; ++t) {
    if ((mode == MatchingMode::Identical) != (t < 0)) continue;
    std::vector<int> rows, cols;
    for (int i = 0; i < n; ++i)
      if (t < 0 || static_cast<int>(f.types[i]) == t) rows.push_back(i);
    for (const Landmark& l : landmarks)
      if (t < 0 || static_cast<int>(l.type) == t) cols.push_back(l.id);
    if (rows.empty() || cols.empty()) continue;
    std::vector<double> squared;
    for (int i : rows)
      for (int c : cols) squared.push_back((landmarks[c].p_world - f.p_world[i]).squaredNorm());
    const int col_count = static_cast<int>(cols.size());
    if (association == Association::NearestNeighbour) {
      for (std::size_t r = 0; r < rows.size(); ++r) {
        int best = -1;
        double best_sq = std::numeric_limits<double>::infinity();
        for (int c = 0; c < col_count; ++c)
          if (squared[r * col_count + c] < best_sq) best_sq = squared[r * col_count + c], best = cols[c];
        out[rows[r]] = best;
      }
      continue;
    }
    std::vector<int> row_to_col(rows.size());
    EXPECT_EQ(solver.solve_squared(squared.data(), static_cast<int>(rows.size()), col_count, 0.0,
                                   row_to_col.data()),
              AssignmentStatus::Ok);
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (row_to_col[r] >= 0) out[rows[r]] = cols[row_to_col[r]];
  }
  return out;
}

// associate() finds each observation's nearest landmark on a grid and solves only the contested
// rows: its matching must be the full-matrix one exactly, ties broken alike (a grid point off by
// one would pick another of two equally near landmarks), for typed and type-agnostic matching, the
// assignment and ICP, on frames near the landmarks, far from them and off the grid.
TEST(Association, GridAssociationIsTheFullMatrixAssociation) {
  detail::Associator associator(adult_map(), 32);  // up to 12 + 2 + 5 observations
  std::mt19937 rng(33);
  int contested = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double spread = trial % 3 == 0 ? 0.3 : (trial % 3 == 1 ? 1.5 : 9.0);
    Frame f = random_frame(rng, spread);
    // Now and then two observations exactly between two landmarks of one type: a tie.
    if (trial % 5 == 0) {
      const auto& landmarks = adult_map().landmarks();
      const Eigen::Vector2d mid = 0.5 * (landmarks[0].p_world + landmarks[1].p_world);
      f.p_world.push_back(mid), f.types.push_back(landmarks[0].type);
      f.p_world.push_back(mid), f.types.push_back(landmarks[0].type);
    }
    // Now and then more goal posts than the map has: that type's rows cannot all be assigned.
    if (trial % 7 == 3)
      for (int k = 0; k < 5; ++k)
        f.p_world.push_back(f.p_world[k % f.p_world.size()] + Eigen::Vector2d(0.3 * k, -0.2 * k)),
            f.types.push_back(LandmarkType::GoalPost);
    const int n = static_cast<int>(f.p_world.size());
    associator.set_frame_types(f.types.data(), n);
    for (const Association association : {Association::OptimalAssignment, Association::NearestNeighbour})
      for (const MatchingMode mode : {MatchingMode::Separate, MatchingMode::Identical}) {
        std::vector<int> got(n);
        associator.associate(f.p_world.data(), n, association, mode, AssignmentMethod::JonkerVolgenantCrouse,
                             0.0, got.data());
        EXPECT_EQ(got, full_matrix_association(f, association, mode))
            << "trial " << trial << " association " << static_cast<int>(association) << " mode "
            << static_cast<int>(mode);
      }
    // How often the assignment had to search (rows whose nearest landmark an earlier row took).
    std::vector<int> nearest(n);
    associator.associate(f.p_world.data(), n, Association::NearestNeighbour, MatchingMode::Identical,
                         AssignmentMethod::JonkerVolgenantCrouse, 0.0, nearest.data());
    std::sort(nearest.begin(), nearest.end());
    contested += std::adjacent_find(nearest.begin(), nearest.end()) != nearest.end() ? 1 : 0;
  }
  EXPECT_GT(contested, 500);  // the searches were exercised, not only the uncontested start
}

// is_nearest_landmark() (the grid's strict test) against a scan of every landmark, near and far,
// at landmarks' midpoints (ties: not strictly nearest) and at the landmarks themselves.
TEST(Association, NearestLandmarkTestAgreesWithAScan) {
  const detail::Associator associator(adult_map(), 16);
  const auto& landmarks = adult_map().landmarks();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(-9.0, 9.0), uy(-6.5, 6.5);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(landmarks.size()) - 1);
  int nearest_count = 0;
  for (int q = 0; q < 20000; ++q) {
    Eigen::Vector2d p(ux(rng), uy(rng));
    if (q % 4 == 0) p = 0.5 * (landmarks[pick(rng)].p_world + landmarks[pick(rng)].p_world);
    if (q % 4 == 1) p = landmarks[pick(rng)].p_world;
    // A random landmark, or (every other query) the first nearest one, tied or not.
    int own = pick(rng);
    if (q % 2 == 1)
      for (const Landmark& l : landmarks)
        if ((l.p_world - p).squaredNorm() < (landmarks[own].p_world - p).squaredNorm()) own = l.id;
    const double own_sq = (landmarks[own].p_world - p).squaredNorm();
    bool truth = true;
    for (const Landmark& l : landmarks) truth = truth && !((l.p_world - p).squaredNorm() < own_sq);
    EXPECT_EQ(associator.is_nearest_landmark(p, own), truth) << "query " << q;
    nearest_count += truth ? 1 : 0;
  }
  EXPECT_GT(nearest_count, 5000);
  EXPECT_LT(nearest_count, 15000);
}

}  // namespace
}  // namespace ilm
