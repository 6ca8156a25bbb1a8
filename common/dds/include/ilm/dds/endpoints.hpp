#pragma once
// Typed DataWriter / DataReader wrappers with QoS from the XML profile of the same name as the
// topic (config/dds/). Each deletes its own entity first, so a listener never outlives its reader.

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "ilm/dds/participant.hpp"

namespace ilm::dds {

template <class T, class PubSubType>
class Writer {
 public:
  Writer(Participant& participant, const std::string& topic, const std::string& profile = "")
      : publisher_(participant.publisher()) {
    writer_ = publisher_->create_datawriter_with_profile(participant.topic<PubSubType>(topic),
                                                         profile.empty() ? topic : profile);
    if (!writer_)
      throw std::runtime_error("cannot create a DataWriter for '" + topic + "' (profile missing?)");
  }
  /// With the profile's QoS changed by `adjust` before the writer exists, so that readers discover
  /// it with its final QoS (a solver's ownership strength: see ownership.hpp).
  Writer(Participant& participant, const std::string& topic,
         const std::function<void(fdds::DataWriterQos&)>& adjust)
      : publisher_(participant.publisher()) {
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(topic, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no DataWriter profile '" + topic + "'");
    adjust(qos);
    writer_ = publisher_->create_datawriter(participant.topic<PubSubType>(topic), qos);
    if (!writer_) throw std::runtime_error("cannot create a DataWriter for '" + topic + "'");
  }
  ~Writer() { publisher_->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  int matched() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  fdds::DataWriter* get() const { return writer_; }

 private:
  fdds::Publisher* publisher_;
  fdds::DataWriter* writer_ = nullptr;
};

/// Calls `on_sample` on a Fast DDS thread for every valid sample taken.
template <class T, class PubSubType>
class Reader : public fdds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&, const fdds::SampleInfo&)>;

  Reader(Participant& participant, const std::string& topic, Callback on_sample,
         const std::string& profile = "")
      : subscriber_(participant.subscriber()), on_sample_(std::move(on_sample)) {
    reader_ = subscriber_->create_datareader_with_profile(participant.topic<PubSubType>(topic),
                                                          profile.empty() ? topic : profile, this);
    if (!reader_)
      throw std::runtime_error("cannot create a DataReader for '" + topic + "' (profile missing?)");
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) on_sample_(sample, info);
  }

 private:
  fdds::Subscriber* subscriber_;
  Callback on_sample_;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace ilm::dds
