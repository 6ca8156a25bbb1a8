#pragma once
// Typed DataWriter / DataReader wrappers with QoS from the XML profile of the same name as the
// topic (config/dds/). Each deletes its own entity first, so a listener never outlives its reader.

#include <atomic>
#include <fastdds/dds/core/status/BaseStatus.hpp>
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

/// How a Reader takes its samples beyond the topic's QoS.
struct ReaderOptions {
  std::string profile;  ///< QoS profile; empty: the one named like the topic
  /// Non-empty: samples of every other robot are taken and dropped before the callback (robot_id
  /// is every robot-specific topic's key, so one domain holds a whole team). Done here, on the
  /// reader's side, not by a ContentFilteredTopic: a writer of another vendor (Cyclone DDS) need
  /// not evaluate Fast DDS's filters, and every reader of a process sees the same samples.
  std::string robot_id;
};

/// The options of a reader of `robot_id`'s samples only, with the topic's own profile.
inline ReaderOptions for_robot(const std::string& robot_id) {
  ReaderOptions options;
  options.robot_id = robot_id;
  return options;
}

/// Calls `on_sample` on a Fast DDS thread for every valid sample taken (of `options.robot_id`
/// only, when that is set), and counts the samples DDS reports lost (lost()).
template <class T, class PubSubType>
class Reader : public fdds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&, const fdds::SampleInfo&)>;

  Reader(Participant& participant, const std::string& topic, Callback on_sample, ReaderOptions options)
      : subscriber_(participant.subscriber()), on_sample_(std::move(on_sample)), robot_id_(options.robot_id) {
    reader_ = subscriber_->create_datareader_with_profile(
        participant.topic<PubSubType>(topic), options.profile.empty() ? topic : options.profile, this);
    if (!reader_)
      throw std::runtime_error("cannot create a DataReader for '" + topic + "' (profile missing?)");
  }
  Reader(Participant& participant, const std::string& topic, Callback on_sample,
         const std::string& profile = "")
      : Reader(participant, topic, std::move(on_sample), ReaderOptions{profile, std::string()}) {}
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
  /// Samples DDS reported lost since the reader exists (SampleLostStatus: a reliable writer's
  /// history overran, or a best-effort sample never arrived in order).
  unsigned long long lost() const { return lost_; }

  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!robot_id_.empty() && sample.robot_id() != robot_id_) continue;  // a teammate's
      on_sample_(sample, info);
    }
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override {
    lost_ = static_cast<unsigned long long>(status.total_count);
  }

 private:
  fdds::Subscriber* subscriber_;
  Callback on_sample_;
  std::string robot_id_;
  fdds::DataReader* reader_ = nullptr;
  std::atomic<unsigned long long> lost_{0};
};

}  // namespace ilm::dds
