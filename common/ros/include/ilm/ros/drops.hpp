#pragma once
// Why a ROS sample (or one item of it) was dropped: every conversion from ROS counts its refusals
// by reason, and the bridge adds them to its `health` detail. A ROS sample comes from another
// team's code: nothing in it is trusted, nothing in it may crash us.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace ilm::ros {

enum class DropReason : std::uint8_t {
  NonFinite,      ///< NaN or infinite number
  OutOfRange,     ///< a coordinate, speed or time beyond any real robot's (the limits of the conversion)
  UnknownRays,    ///< a marking intersection whose num_rays is not 2 (L), 3 (T) or 4 (X)
  BadConfidence,  ///< a confidence neither in (0, 1] nor -1 (unknown)
  WrongFrame,     ///< a header frame_id the bridge cannot place (not the configured frame)
  BadQuaternion,  ///< an orientation of (near) zero norm
  TooMany,        ///< items beyond what one `detections` sample holds (256)
};
inline constexpr std::size_t kDropReasonCount = 7;

/// "non_finite", "out_of_range", "unknown_rays", "bad_confidence", "wrong_frame", "bad_quaternion",
/// "too_many": the spelling of the health detail.
std::string_view to_string(DropReason reason);

struct DropCounts {
  std::array<std::uint64_t, kDropReasonCount> by_reason{};

  void add(DropReason reason, std::uint64_t n = 1) { by_reason[static_cast<std::size_t>(reason)] += n; }
  void add(const DropCounts& other);
  std::uint64_t count(DropReason reason) const { return by_reason[static_cast<std::size_t>(reason)]; }
  std::uint64_t total() const;
  /// "non_finite=2 unknown_rays=1": the reasons with a count, in enum order; "" when none.
  std::string to_string() const;
};

}  // namespace ilm::ros
