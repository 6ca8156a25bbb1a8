#pragma once
// Frames a best-effort topic lost on the way to the monitor, from the gaps in frame_id: detections
// and landmarks carry the camera frame's number, so a lossy link (a robot and a laptop on a
// lossy wireless network) shows up as missing numbers. Vendor-neutral (no DDS status is needed) and
// blind to reordering, which best-effort UDP on one link does not do here.

#include <cstdint>
#include <optional>

namespace ilm {

class FrameGaps {
 public:
  /// A jump this large, or a frame number that goes back, is a restarted source (a new ilm-sim,
  /// a replay), not loss: counting restarts from the new number.
  static constexpr std::uint64_t kRestartJump = 1000;

  void add(std::uint64_t frame_id) {
    ++received_;
    if (last_ && frame_id > *last_ && frame_id - *last_ <= kRestartJump) missed_ += frame_id - *last_ - 1;
    last_ = frame_id;
  }
  std::uint64_t missed() const { return missed_; }
  std::uint64_t received() const { return received_; }
  /// missed / (missed + received); 0 before any frame.
  double missed_fraction() const {
    const std::uint64_t total = missed_ + received_;
    return total ? static_cast<double>(missed_) / static_cast<double>(total) : 0.0;
  }

 private:
  std::optional<std::uint64_t> last_;
  std::uint64_t missed_ = 0, received_ = 0;
};

}  // namespace ilm
