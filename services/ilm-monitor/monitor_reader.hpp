#pragma once
// A DataReader like dds::Reader that also counts the samples DDS reports lost (SampleLostStatus):
// the monitor reports them for the reliable topics, and common/dds's Reader has no hook for it.

#include <atomic>
#include <fastdds/dds/core/status/BaseStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "ilm/dds/participant.hpp"

namespace ilm {

template <class T, class PubSubType>
class MonitorReader : public dds::fdds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&)>;

  MonitorReader(dds::Participant& participant, const std::string& topic, Callback on_sample)
      : subscriber_(participant.subscriber()), on_sample_(std::move(on_sample)) {
    reader_ = subscriber_->create_datareader_with_profile(participant.topic<PubSubType>(topic), topic, this);
    if (!reader_)
      throw std::runtime_error("cannot create a DataReader for '" + topic + "' (profile missing?)");
  }
  ~MonitorReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  MonitorReader(const MonitorReader&) = delete;
  MonitorReader& operator=(const MonitorReader&) = delete;

  void on_data_available(dds::fdds::DataReader* reader) override {
    T sample;
    dds::fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) on_sample_(sample);
  }
  void on_sample_lost(dds::fdds::DataReader*, const dds::fdds::SampleLostStatus& status) override {
    lost_ = static_cast<unsigned long long>(status.total_count);
  }
  unsigned long long lost() const { return lost_; }

 private:
  dds::fdds::Subscriber* subscriber_;
  Callback on_sample_;
  dds::fdds::DataReader* reader_ = nullptr;
  std::atomic<unsigned long long> lost_{0};
};

}  // namespace ilm
