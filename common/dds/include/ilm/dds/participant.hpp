#pragma once
// One DomainParticipant per process (several participants in one process can deadlock
// on delete), created from the XML profiles so that QoS and transports live in config/dds/, not in
// code: a participant file (loopback.xml by default; two_host.xml or two_host_discovery.xml for a
// robot and a laptop, with the addresses from the environment: host_network.hpp) and the topic
// QoS of topics.xml, which every deployment shares. The destructor deletes every contained entity and then
// the participant, without which a Fast DDS process can hang at exit.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>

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

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }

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

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace ilm::dds
