#pragma once
// One DomainParticipant per process (several participants in one process can deadlock
// on delete), created from the XML profiles so that QoS and transports live in config/dds/, not in
// code: a participant file (loopback.xml by default; two_host.xml or two_host_discovery.xml for a
// robot and a laptop, with the addresses from the environment: host_network.hpp) and the topic
// QoS of topics.xml, which every deployment shares. The destructor deletes every contained entity and then
// the participant, without which a Fast DDS process can hang at exit.
//
// A process stalled for longer than its peers' lease of it (stopped by a debugger or SIGSTOP,
// starved of CPU) is dropped by them, while it may keep them: on its return Fast DDS 2.9 can then
// leave the two sides unmatched for good (the side that kept the other believes its discovery
// data delivered and ignores the other's new requests for it). The participant therefore watches
// its own wake-ups and, after a stall that long, rejoins the domain as a new participant: every
// entity made through participant_entity.hpp is made again, with the QoS it had, and the peers
// discover it from scratch as they do a restarted process (docs/robustness.md).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ilm/dds/participant_entity.hpp"

namespace ilm::dds {

namespace fdds = eprosima::fastdds::dds;

/// The profile file of this checkout (config/dds/loopback.xml): loopback only, the default.
std::string default_profiles_path();

/// The topic QoS loaded with `profiles_path`: topics.xml beside it, or else this checkout's
/// config/dds/topics.xml (a team's own participant file elsewhere keeps the product's topic QoS).
std::string topic_profiles_path(const std::string& profiles_path);

/// Loads `profiles_path` and topic_profiles_path of it, and returns the QoS of its participant
/// profile as the file states it (no addresses or security from the environment yet). Throws
/// std::runtime_error naming the file or the profile.
fdds::DomainParticipantQos load_participant_qos(const std::string& profiles_path,
                                                const std::string& participant_profile = "ilm_participant");

class Participant {
 public:
  /// Loads `profiles_path` (and topic_profiles_path of it), binds the participant profile
  /// `participant_profile` to the addresses of the environment (host_network.hpp) and creates
  /// the participant on `domain_id`. Throws std::runtime_error naming the file or the profile when that
  /// fails: a process must never fall back to Fast DDS's defaults (multicast on every interface).
  Participant(int domain_id, const std::string& profiles_path, const std::string& name,
              const std::string& participant_profile = "ilm_participant");
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The current DomainParticipant and its default publisher and subscriber: replaced by a
  /// rejoin, so only an entity's `make` (participant_entity.hpp) may use them.
  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }

  /// Held while an entity is made and attached, or detached and deleted: a rejoin waits.
  std::unique_lock<std::recursive_mutex> hold_entities() {
    return std::unique_lock<std::recursive_mutex>(entities_mutex_);
  }
  /// Entities made again by rejoin(); with hold_entities() held.
  void attach(ParticipantEntity& entity, ParticipantEntity::Kind kind);
  void detach(ParticipantEntity& entity);

  /// Leaves the domain and joins it again as a new participant, with the same QoS: deletes every
  /// attached entity (readers first), the DomainParticipant, then makes them again (readers
  /// last). The stall watch calls it; false when the new participant could not be made (the
  /// watch tries again).
  bool rejoin();
  /// Rejoins so far (a stall each).
  unsigned rejoins() const { return rejoins_; }
  /// [ms] how long a stall must be to rejoin after it: the lease the peers hold of this
  /// participant less one announcement period; 0: no watch (an infinite lease).
  static std::chrono::milliseconds stall_threshold(const fdds::DomainParticipantQos& qos);

  /// The topic `name` of type PubSubType, registering the type on first use.
  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    fdds::TypeSupport type(new PubSubType());
    type.register_type(participant_);
    return topics_[name] = create_topic(name, type.get_type_name());
  }

 private:
  fdds::Topic* create_topic(const std::string& name, const std::string& type_name);
  /// Creates the DomainParticipant and its default publisher and subscriber from qos_.
  void join();
  /// Deletes them (and everything still contained).
  void leave();
  /// The stall watch's thread: rejoins after a wake-up `threshold` late.
  void watch_for_stalls(std::chrono::milliseconds threshold);

  int domain_id_;
  std::string profiles_path_;
  fdds::DomainParticipantQos qos_;
  std::vector<std::string> partitions_;  ///< of the default publisher and subscriber
  std::recursive_mutex entities_mutex_;
  std::vector<std::pair<ParticipantEntity*, ParticipantEntity::Kind>> entities_;
  std::atomic<unsigned> rejoins_{0};
  std::mutex watch_mutex_;
  std::condition_variable watch_wake_;
  bool stop_watch_ = false;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  std::thread watch_;  // started last, joined first
};

}  // namespace ilm::dds
