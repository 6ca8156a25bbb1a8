#pragma once
// Which frames a solver takes, by their stamps (shared by ilm-solver and ilm-amcl, so that both
// answer the same frames): a frame older than the last one taken is stale or reordered; one far
// ahead of it carries a bogus stamp (which, if taken, would make every real frame after it look
// stale). Both are dropped until frames keep coming on the other timeline: then the source's clock
// really moved (a replay restarted, a clock stepped, the camera paused) and its new timeline is taken.

namespace ilm {

class FrameTimeline {
 public:
  /// [s] a frame stamped this long after the last taken one is off the timeline (a bogus stamp).
  static constexpr double kMaxFrameGap = 2.0;
  /// Frames in a row off the timeline after which their timeline is taken.
  static constexpr int kNewTimelineAfter = 10;

  /// True when the frame stamped t [s] is to be dropped.
  bool off(double t) {
    if (last_ < 0.0 || (t >= last_ && t <= last_ + kMaxFrameGap)) {
      off_in_a_row_ = 0;
      return false;
    }
    return ++off_in_a_row_ < kNewTimelineAfter;
  }
  /// The frame stamped t was valid and solved: it moves the timeline (a malformed one must not).
  void take(double t) { last_ = t; }

 private:
  double last_ = -1.0;  ///< [s] stamp of the last frame taken
  int off_in_a_row_ = 0;
};

}  // namespace ilm
