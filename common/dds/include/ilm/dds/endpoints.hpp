#pragma once
// Typed DataWriter / DataReader wrappers with QoS from the XML profile of the same name as the
// topic (config/dds/). Each deletes its own entity first, so a listener never outlives its reader,
// and holds it through participant_entity.hpp, so a rejoin of the participant makes it again.

#include <algorithm>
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
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "ilm/dds/callback_dispatch.hpp"
#include "ilm/dds/participant.hpp"
#include "ilm/dds/participant_entity.hpp"

namespace ilm::dds {

/// `qos` keeping `depth` samples per instance when depth > 0, else as it is.
fdds::DataReaderQos with_depth(fdds::DataReaderQos qos, int depth);

/// The QoS of the DataWriter profile `profile` (config/dds/topics.xml); throws std::runtime_error
/// when there is none.
fdds::DataWriterQos writer_qos_from_profile(Participant& participant, const std::string& profile);
/// The same for a DataReader profile.
fdds::DataReaderQos reader_qos_from_profile(Participant& participant, const std::string& profile);

/// A DataReader of `topic` on the participant's subscriber (`partition` empty) or on a Subscriber
/// of its own in DDS partition `partition` (the participant's subscriber has none: team/pose lives
/// in team_<team>, ilm/dds/team.hpp); nullptr when it cannot be made.
fdds::DataReader* create_reader_in(Participant& participant, fdds::TopicDescription* topic,
                                   const fdds::DataReaderQos& qos, fdds::DataReaderListener* listener,
                                   const std::string& partition);
/// Deletes a reader create_reader_in() made with the same `partition`, and its own Subscriber.
void delete_reader_in(Participant& participant, fdds::DataReader* reader, const std::string& partition);

template <class T, class PubSubType>
class Writer {
 public:
  /// With the QoS of the profile `profile` (empty: the one named like the topic).
  Writer(Participant& participant, const std::string& topic, const std::string& profile = "")
      : Writer(participant, topic, writer_qos_from_profile(participant, profile.empty() ? topic : profile)) {}
  /// With the profile's QoS changed by `adjust` before the writer exists, so that readers discover
  /// it with its final QoS (a solver's ownership strength: see ownership.hpp).
  Writer(Participant& participant, const std::string& topic,
         const std::function<void(fdds::DataWriterQos&)>& adjust)
      : Writer(participant, topic, adjusted(writer_qos_from_profile(participant, topic), adjust)) {}
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const T& sample) { return entity_.write(const_cast<T*>(&sample)); }
  int matched() const { return entity_.matched(); }
  /// The DataWriter behind it, for its QoS and acknowledgments (it is replaced by a rejoin).
  WriterEntity& entity() { return entity_; }

 private:
  Writer(Participant& participant, const std::string& topic, const fdds::DataWriterQos& qos)
      : entity_(
            participant, "'" + topic + "'", qos,
            [&participant, topic](const fdds::DataWriterQos& q) -> fdds::DataWriter* {
              if (!participant.publisher()) return nullptr;
              return participant.publisher()->create_datawriter(participant.topic<PubSubType>(topic), q);
            },
            [&participant](fdds::DataWriter* w) { participant.publisher()->delete_datawriter(w); }) {}
  static fdds::DataWriterQos adjusted(fdds::DataWriterQos qos,
                                      const std::function<void(fdds::DataWriterQos&)>& adjust) {
    adjust(qos);
    return qos;
  }

  WriterEntity entity_;
};

/// How a Reader takes its samples beyond the topic's QoS.
struct ReaderOptions {
  std::string profile;  ///< QoS profile; empty: the one named like the topic
  /// Non-empty: samples of every other robot are taken and dropped before the callback (robot_id
  /// is every robot-specific topic's key, so one domain holds a whole team). Done here, on the
  /// reader's side, not by a ContentFilteredTopic: a writer of another vendor (Cyclone DDS) need
  /// not evaluate Fast DDS's filters, and every reader of a process sees the same samples.
  std::string robot_id;
  /// > 0: keep this many samples per instance instead of the profile's (a reader keeping one
  /// takes only the newest of a burst that arrives before its callback runs; a recorder or a test
  /// that counts every sample keeps more).
  int depth = 0;
  /// Non-empty: the reader is in this DDS partition (on a Subscriber of its own), e.g.
  /// team_partition("team1") for team/pose; empty: the default partition, as every other topic.
  std::string partition;
};

/// The options of a reader that keeps `depth` samples per instance, with the topic's own profile.
inline ReaderOptions keeping(int depth) {
  ReaderOptions options;
  options.depth = depth;
  return options;
}

/// The options of a reader of `robot_id`'s samples only, with the topic's own profile.
inline ReaderOptions for_robot(const std::string& robot_id) {
  ReaderOptions options;
  options.robot_id = robot_id;
  return options;
}

/// The options of a reader of `robot_id`'s samples with the reader profile `profile` (e.g.
/// fused_state_latest: the newest state, best effort).
inline ReaderOptions newest_of_robot(const std::string& profile, const std::string& robot_id) {
  ReaderOptions options = for_robot(robot_id);
  options.profile = profile;
  return options;
}

/// True for a type with a robot_id() member: ours. ROS 2 types (ilm-ros-bridge) have none; their
/// readers cannot filter by robot (ReaderOptions::robot_id must stay empty).
template <class T, class = void>
struct has_robot_id : std::false_type {};
template <class T>
struct has_robot_id<T, std::void_t<decltype(std::declval<const T&>().robot_id())>> : std::true_type {};

/// A Reader's callback as its deferred runs hold it (callback_dispatch.hpp): they may run after
/// the Reader is gone, and then do nothing. One runs at a time.
template <class T>
class ReaderCallback {
 public:
  using Function = std::function<void(const T&, const fdds::SampleInfo&)>;
  explicit ReaderCallback(Function function) : function_(std::move(function)) {}
  void operator()(const T& sample, const fdds::SampleInfo& info) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (function_) function_(sample, info);
  }
  /// No call after this returns (it waits for one under way).
  void end() {
    std::lock_guard<std::mutex> lock(mutex_);
    function_ = nullptr;
  }

 private:
  std::mutex mutex_;
  Function function_;
};

/// Calls `on_sample` for every valid sample taken (of `options.robot_id` only, when that is set),
/// on a Fast DDS thread or, when the sample was delivered inside another callback or a write (the
/// intra-process delivery of components in one process), after it (callback_dispatch.hpp); and
/// counts the samples DDS reports lost (lost()).
template <class T, class PubSubType>
class Reader : public fdds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&, const fdds::SampleInfo&)>;

  Reader(Participant& participant, const std::string& topic, Callback on_sample, ReaderOptions options)
      : on_sample_(std::make_shared<ReaderCallback<T>>(std::move(on_sample))),
        robot_id_(options.robot_id),
        entity_(
            participant, "'" + topic + "'",
            [this, &participant, topic, partition = options.partition,
             qos = with_depth(
                 reader_qos_from_profile(participant, options.profile.empty() ? topic : options.profile),
                 options.depth)]() -> fdds::DataReader* {
              if (!participant.subscriber()) return nullptr;
              return create_reader_in(participant, participant.topic<PubSubType>(topic), qos, this,
                                      partition);
            },
            [&participant, partition = options.partition](fdds::DataReader* r) {
              delete_reader_in(participant, r, partition);
            }) {}
  Reader(Participant& participant, const std::string& topic, Callback on_sample,
         const std::string& profile = "")
      : Reader(participant, topic, std::move(on_sample),
               ReaderOptions{profile, std::string(), 0, std::string()}) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const { return entity_.matched(); }
  /// Samples DDS reported lost since the reader exists (SampleLostStatus: a reliable writer's
  /// history overran, or a best-effort sample never arrived in order).
  unsigned long long lost() const { return lost_; }

  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if constexpr (has_robot_id<T>::value)
        if (!robot_id_.empty() && sample.robot_id() != robot_id_) continue;  // a teammate's
      if (callback_may_run_now()) {
        const CallbackScope scope;
        (*on_sample_)(sample, info);
      } else {
        defer_callback([callback = on_sample_, sample, info] { (*callback)(sample, info); });
      }
    }
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override {
    // The change, not the total: a rejoin makes a new DataReader, whose total starts again.
    lost_ += static_cast<unsigned long long>(std::max(status.total_count_change, 0));
  }

 private:
  std::shared_ptr<ReaderCallback<T>> on_sample_;
  std::string robot_id_;
  std::atomic<unsigned long long> lost_{0};
  ReaderEntity entity_;  // last: deleted first, so no callback runs into the members above
};

}  // namespace ilm::dds
