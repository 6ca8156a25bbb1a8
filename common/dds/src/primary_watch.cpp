#include "ilm/dds/primary_watch.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <stdexcept>
#include <utility>

#include "ilm_msgs/ilm_msgsPubSubTypes.h"

namespace ilm::dds {

PrimaryWatch::PrimaryWatch(Participant& participant, std::string robot_id, std::string self,
                           std::function<void()> on_lost)
    : subscriber_(participant.subscriber()),
      robot_id_(std::move(robot_id)),
      self_(std::move(self)),
      on_lost_(std::move(on_lost)),
      thread_([this] { run(); }) {
  reader_ = subscriber_->create_datareader_with_profile(
      participant.topic<msg::PoseEstimatePubSubType>("pose_estimate"), "pose_estimate", this);
  if (!reader_) {
    stop();
    throw std::runtime_error("cannot create a DataReader for 'pose_estimate' (profile missing?)");
  }
}

PrimaryWatch::~PrimaryWatch() {
  reader_->set_listener(nullptr);
  subscriber_->delete_datareader(reader_);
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
