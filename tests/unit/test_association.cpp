// The association step's shortcuts (common/core/src/association.hpp, internal to ilm_core), checked
// against the association they stand in for on random frames: observations scattered around map
// landmarks, several per type, so that the typed assignment often has to give an observation
// another than its nearest landmark of its type.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "../../common/core/src/association.hpp"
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

}  // namespace
}  // namespace ilm
