// Bad input never crashes and never throws from a solve: each case has a defined status.
#include <gtest/gtest.h>

#include <limits>
#include <set>

#include "ilm/core/estimation/iterative_solver.hpp"
#include "test_helpers.hpp"

namespace ilm {
namespace {

struct BadFrame {
  const char* name;
  std::vector<Observation> observations;
  Pose2 guess;
  SolveStatus expected;
};

std::vector<Observation> good_frame() {
  // Seen from the centre spot facing the opponent goal: centre circle crosses, penalty mark, ...
  return {{LandmarkType::X, {0.0, 1.5}, 1.0},
          {LandmarkType::X, {0.0, -1.5}, 1.0},
          {LandmarkType::X, {4.9, 0.0}, 1.0},
          {LandmarkType::L, {4.0, 3.0}, 1.0},
          {LandmarkType::L, {4.0, -3.0}, 1.0}};
}

std::vector<BadFrame> bad_frames() {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<BadFrame> cases;
  auto with = [](auto change) {
    auto frame = good_frame();
    change(frame);
    return frame;
  };
  cases.push_back({"Empty", {}, {}, SolveStatus::TooFewLandmarks});
  cases.push_back({"OneLandmark", {{LandmarkType::X, {1.0, 0.0}, 1.0}}, {}, SolveStatus::TooFewLandmarks});
  cases.push_back({"LandmarkAKilometreAway",
                   with([&](auto& f) { f[1].p_body.y() = 1000.0; }),
                   {},
                   SolveStatus::InvalidInput});
  cases.push_back(
      {"NanCoordinate", with([&](auto& f) { f[2].p_body.x() = nan; }), {}, SolveStatus::InvalidInput});
  cases.push_back(
      {"InfiniteCoordinate", with([&](auto& f) { f[0].p_body.y() = -inf; }), {}, SolveStatus::InvalidInput});
  cases.push_back(
      {"NanConfidence", with([&](auto& f) { f[1].confidence = nan; }), {}, SolveStatus::InvalidInput});
  cases.push_back(
      {"NegativeConfidence", with([&](auto& f) { f[1].confidence = -1.0; }), {}, SolveStatus::InvalidInput});
  cases.push_back({"UnknownType",
                   with([](auto& f) { f[3].type = static_cast<LandmarkType>(9); }),
                   {},
                   SolveStatus::InvalidInput});
  cases.push_back({"NanGuess", good_frame(), {nan, 0.0, 0.0}, SolveStatus::InvalidInput});
  cases.push_back({"InfiniteGuessHeading", good_frame(), {0.0, 0.0, inf}, SolveStatus::InvalidInput});
  std::vector<Observation> huge(10000, Observation{LandmarkType::L, {1.0, 1.0}, 1.0});
  cases.push_back({"TenThousandLandmarks", huge, {}, SolveStatus::TooManyLandmarks});
  std::vector<Observation> same_spot(20, Observation{LandmarkType::X, {2.0, 0.0}, 1.0});
  cases.push_back({"TwentyCopiesOfOneDetection", same_spot, {}, SolveStatus::TooFewLandmarks});
  cases.push_back({"AllAtOnePointDifferentTypes",
                   {{LandmarkType::L, {2.0, 0.0}, 1.0},
                    {LandmarkType::T, {2.0, 0.0}, 1.0},
                    {LandmarkType::X, {2.0, 0.0}, 1.0}},
                   {},
                   SolveStatus::DegenerateGeometry});
  cases.push_back({"ZeroConfidenceEverywhere",
                   with([](auto& f) {
                     for (auto& o : f) o.confidence = 0.0;
                   }),
                   {},
                   SolveStatus::TooFewLandmarks});
  return cases;
}

class BadInput : public ::testing::TestWithParam<BadFrame> {};

TEST_P(BadInput, GivesADefinedStatusWithoutThrowing) {
  IterativeSolver solver(FieldMap::from_dimensions(FieldDimensions::adult_size()), IlmConfig{});
  SolveResult result;
  EXPECT_NO_THROW(result = solver.solve(GetParam().observations, GetParam().guess));
  EXPECT_EQ(to_string(result.status), to_string(GetParam().expected));
  // The solver is still usable afterwards.
  const SolveResult good = solver.solve(good_frame(), {0.1, 0.1, 0.05});
  EXPECT_EQ(good.status, SolveStatus::Ok);
  EXPECT_POSE_NEAR(good.pose, (Pose2{0.0, 0.0, 0.0}), 1e-9, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Frames, BadInput, ::testing::ValuesIn(bad_frames()),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(BadInput, StatusWordsAreDistinct) {
  std::set<std::string_view> words;
  for (int s = 0; s <= static_cast<int>(SolveStatus::NotLocalized); ++s)
    words.insert(to_string(static_cast<SolveStatus>(s)));
  EXPECT_EQ(words.size(), static_cast<std::size_t>(SolveStatus::NotLocalized) + 1);
  EXPECT_EQ(to_string(SolveStatus::Ok), "ok");
  EXPECT_EQ(to_string(SolveStatus::TooFewLandmarks), "too_few_landmarks");
  EXPECT_EQ(to_string(SolveStatus::InvalidInput), "invalid_input");
}

}  // namespace
}  // namespace ilm
