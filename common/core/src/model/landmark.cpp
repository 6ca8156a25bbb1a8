#include "ilm/core/model/landmark.hpp"

namespace ilm {

std::string_view to_string(LandmarkType type) {
  switch (type) {
    case LandmarkType::L:
      return "L";
    case LandmarkType::T:
      return "T";
    case LandmarkType::X:
      return "X";
    case LandmarkType::GoalPost:
      return "goalpost";
  }
  return "unknown";
}

std::optional<LandmarkType> landmark_type_from_string(std::string_view text) {
  if (text == "L") return LandmarkType::L;
  if (text == "T") return LandmarkType::T;
  if (text == "X") return LandmarkType::X;
  if (text == "goalpost") return LandmarkType::GoalPost;
  return std::nullopt;
}

}  // namespace ilm
