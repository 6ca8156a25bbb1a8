#pragma once
// A backup solver's view of pose_estimate, for a faster failover (readers are to switch to
// the backup within 250 ms). When the primary dies, every EXCLUSIVE reader drops its ownership 200 ms
// (the deadline) after the primary's last sample, and then takes the next sample of any writer.
// Both solvers answer the same 20 Hz frames, so the backup's samples arrive in step with the
// primary's: the backup's sample of the frame at which the deadline expires arrives just before
// or just after it, and if before, is rejected, and the readers wait one more frame (up to 250 ms
// after the kill). This reader, with the same profile as fusion's,
// misses the same deadline at the same moment; the backup then publishes again its newest
// estimate, which no reader has taken (they rejected it), so the readers switch at once.
//
// The callback runs on the watch's own thread: written from Fast DDS's event thread (where the
// deadline is reported), a reliable sample deadlocked the process here.

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ilm/dds/participant.hpp"
#include "ilm/dds/participant_entity.hpp"
#include "ilm_msgs/ilm_msgs.h"

namespace ilm::dds {

/// A solver's newest published estimate, kept for the one re-send when the primary is lost.
class LastEstimate {
 public:
  /// [s] only an estimate this fresh (of the last frame or two) is sent again: the readers would
  /// otherwise take a stale pose.
  static constexpr double kMaxResendAge = 0.1;

  void sent(const msg::PoseEstimate& estimate) {
    last_ = estimate;
    sent_at_ = std::chrono::steady_clock::now();
    resent_ = false;
  }
  /// The estimate to send again now, once and only while current; nullptr otherwise.
  const msg::PoseEstimate* take_for_resend() {
    const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent_at_).count();
    if (!last_ || resent_ || age > kMaxResendAge) return nullptr;
    resent_ = true;
    return &*last_;
  }

 private:
  std::optional<msg::PoseEstimate> last_;
  std::chrono::steady_clock::time_point sent_at_;
  bool resent_ = false;
};

class PrimaryWatch : public fdds::DataReaderListener {
 public:
  /// `on_lost` runs on the watch's thread when the deadline of `robot_id`'s estimates is missed
  /// after samples of a solver other than `self` (this process's own stall is not a failover).
  PrimaryWatch(Participant& participant, std::string robot_id, std::string self,
               std::function<void()> on_lost);
  ~PrimaryWatch() override;
  PrimaryWatch(const PrimaryWatch&) = delete;
  PrimaryWatch& operator=(const PrimaryWatch&) = delete;

  /// The solver whose estimates the readers took last ("" before any).
  std::string primary() const;

  void on_data_available(fdds::DataReader* reader) override;
  void on_requested_deadline_missed(fdds::DataReader* reader,
                                    const fdds::RequestedDeadlineMissedStatus& status) override;

 private:
  void run();
  void stop();

  std::string robot_id_, self_;
  std::function<void()> on_lost_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::string primary_;
  fdds::InstanceHandle_t own_instance_;  ///< this robot's pose_estimate instance, once seen
  bool lost_ = false, stop_ = false;
  std::thread thread_;
  std::optional<ReaderEntity> reader_;  // made once the thread runs, deleted before it stops
};

}  // namespace ilm::dds
