#include "ilm/ros/vision.hpp"

#include <cmath>

#include "ilm/ros/stamp.hpp"

namespace ilm::ros {
namespace {

// Why a whole sample with this header is refused, if it is.
std::optional<DropReason> header_refusal(const Header& header, const VisionLimits& limits) {
  if (!header.frame_id().empty() && header.frame_id() != limits.body_frame) return DropReason::WrongFrame;
  if (!is_valid(header.stamp())) return DropReason::OutOfRange;
  return std::nullopt;
}

// Adds the item at (x, y) of `type` to `out`, or counts why not.
void add_item(double x, double y, float ros_confidence, ilm::LandmarkType type, const VisionLimits& limits,
              VisionConversion& out) {
  if (!std::isfinite(x) || !std::isfinite(y) || std::isnan(ros_confidence)) {
    out.dropped.add(DropReason::NonFinite);
    return;
  }
  if (std::abs(x) > limits.max_abs_coordinate || std::abs(y) > limits.max_abs_coordinate) {
    out.dropped.add(DropReason::OutOfRange);
    return;
  }
  const std::optional<double> confidence = confidence_of(ros_confidence, limits.unknown_confidence);
  if (!confidence) {
    out.dropped.add(DropReason::BadConfidence);
    return;
  }
  if (out.observations.size() >= limits.max_items) {
    out.dropped.add(DropReason::TooMany);
    return;
  }
  ilm::Observation observation;
  observation.type = type;
  observation.p_body = {x, y};
  observation.confidence = *confidence;
  out.observations.push_back(observation);
}

}  // namespace

std::optional<ilm::LandmarkType> intersection_type(std::int32_t num_rays) {
  switch (num_rays) {
    case 2:
      return ilm::LandmarkType::L;
    case 3:
      return ilm::LandmarkType::T;
    case 4:
      return ilm::LandmarkType::X;
    default:
      return std::nullopt;
  }
}

std::optional<double> confidence_of(float ros_confidence, double unknown) {
  if (ros_confidence == -1.0f) return unknown;
  if (!(ros_confidence > 0.0f) || !(ros_confidence <= 1.0f)) return std::nullopt;
  return static_cast<double>(ros_confidence);
}

VisionConversion from_ros(const MarkingArray& sample, const VisionLimits& limits) {
  VisionConversion out;
  const auto& items = sample.intersections();
  if (const auto refusal = header_refusal(sample.header(), limits)) {
    out.dropped.add(*refusal, items.size());
    return out;
  }
  out.ignored = sample.ellipses().size() + sample.segments().size();
  out.observations.reserve(std::min(items.size(), limits.max_items));
  for (const MarkingIntersection& item : items) {
    const std::optional<ilm::LandmarkType> type = intersection_type(item.num_rays());
    if (!type) {
      out.dropped.add(DropReason::UnknownRays);
      continue;
    }
    add_item(item.center().x(), item.center().y(), item.confidence().confidence(), *type, limits, out);
  }
  return out;
}

VisionConversion from_ros(const GoalpostArray& sample, const VisionLimits& limits) {
  VisionConversion out;
  const auto& posts = sample.posts();
  if (const auto refusal = header_refusal(sample.header(), limits)) {
    out.dropped.add(*refusal, posts.size());
    return out;
  }
  out.observations.reserve(std::min(posts.size(), limits.max_items));
  for (const Goalpost& post : posts) {
    // The box's centre is half-way up the post; its x, y are the post's ground point in base_footprint.
    const Point& centre = post.bb().center().position();
    add_item(centre.x(), centre.y(), post.confidence().confidence(), ilm::LandmarkType::GoalPost, limits,
             out);
  }
  return out;
}

}  // namespace ilm::ros
