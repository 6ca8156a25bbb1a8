#include "ilm/dds/primary_watch.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <stdexcept>
#include <utility>

#include "ilm/dds/endpoints.hpp"
#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::dds {

PrimaryWatch::PrimaryWatch(Participant& participant, std::string robot_id, std::string self,
                           std::function<void()> on_lost)
    : robot_id_(std::move(robot_id)),
      self_(std::move(self)),
      on_lost_(std::move(on_lost)),
      thread_([this] { run(); }) {
  try {
    reader_.emplace(
        participant, "'pose_estimate' (the primary's watch)",
        [this, &participant,
         qos = reader_qos_from_profile(participant, "pose_estimate")]() -> fdds::DataReader* {
          if (!participant.subscriber()) return nullptr;
          return participant.subscriber()->create_datareader(
              participant.topic<msg::PoseEstimatePubSubType>("pose_estimate"), qos, this);
        },
        [&participant](fdds::DataReader* r) { participant.subscriber()->delete_datareader(r); });
  } catch (...) {
    stop();
    throw;
  }
}

PrimaryWatch::~PrimaryWatch() {
  reader_.reset();
  stop();
}

void PrimaryWatch::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void PrimaryWatch::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || lost_; });
    if (stop_) return;
    lost_ = false;
    lock.unlock();
    on_lost_();
    lock.lock();
  }
}

std::string PrimaryWatch::primary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return primary_;
}

void PrimaryWatch::on_data_available(fdds::DataReader* reader) {
  msg::PoseEstimate sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || sample.robot_id() != robot_id_) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    primary_ = sample.solver().to_string();
    own_instance_ = info.instance_handle;
  }
}

void PrimaryWatch::on_requested_deadline_missed(fdds::DataReader*,
                                                const fdds::RequestedDeadlineMissedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The deadline is per instance: in a team on one domain, another robot's silent primary is
    // not this robot's failover.
    if (primary_.empty() || primary_ == self_ || status.last_instance_handle != own_instance_) return;
    lost_ = true;
  }
  wake_.notify_one();
}

}  // namespace ilm::dds
