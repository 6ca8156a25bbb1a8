#include "ilm/ros/drops.hpp"

namespace ilm::ros {

std::string_view to_string(DropReason reason) {
  switch (reason) {
    case DropReason::NonFinite:
      return "non_finite";
    case DropReason::OutOfRange:
      return "out_of_range";
    case DropReason::UnknownRays:
      return "unknown_rays";
    case DropReason::BadConfidence:
      return "bad_confidence";
    case DropReason::WrongFrame:
      return "wrong_frame";
    case DropReason::BadQuaternion:
      return "bad_quaternion";
    case DropReason::TooMany:
      return "too_many";
  }
  return "unknown";
}

void DropCounts::add(const DropCounts& other) {
  for (std::size_t i = 0; i < kDropReasonCount; ++i) by_reason[i] += other.by_reason[i];
}

std::uint64_t DropCounts::total() const {
  std::uint64_t sum = 0;
  for (const auto n : by_reason) sum += n;
  return sum;
}

std::string DropCounts::to_string() const {
  std::string out;
  for (std::size_t i = 0; i < kDropReasonCount; ++i) {
    if (by_reason[i] == 0) continue;
    if (!out.empty()) out += ' ';
    out += std::string(ros::to_string(static_cast<DropReason>(i))) + "=" + std::to_string(by_reason[i]);
  }
  return out;
}

}  // namespace ilm::ros
