#include "ilm/dds/participant.hpp"

#include <fastrtps/types/TypesBase.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <stdexcept>

#include "ilm/dds/host_network.hpp"
#include "ilm/dds/security.hpp"
#include "ilm/dds/security_environment.hpp"
#include "ilm/dds/team.hpp"

namespace ilm::dds {

using eprosima::fastrtps::types::ReturnCode_t;

std::string default_profiles_path() {
  return ILM_DEFAULT_DDS_PROFILES;
}

std::string topic_profiles_path(const std::string& profiles_path) {
  const std::filesystem::path beside = std::filesystem::path(profiles_path).parent_path() / "topics.xml";
  if (std::filesystem::exists(beside)) return beside.string();
  return (std::filesystem::path(ILM_DEFAULT_DDS_PROFILES).parent_path() / "topics.xml").string();
}

fdds::DomainParticipantQos load_participant_qos(const std::string& profiles_path,
                                                const std::string& participant_profile) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string topics_path = topic_profiles_path(profiles_path);
  for (const std::string& path : {topics_path, profiles_path})
    if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(path + ": cannot load the DDS XML profiles");
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(profiles_path + ": no participant profile '" + participant_profile + "'");
  return qos;
}

Participant::Participant(int domain_id, const std::string& profiles_path, const std::string& name,
                         const std::string& participant_profile)
    : domain_id_(domain_id), profiles_path_(profiles_path) {
  qos_ = load_participant_qos(profiles_path, participant_profile);
  apply_host_network(qos_, host_network_from_environment(), profiles_path);
  const std::optional<SecuritySettings> security = security_from_environment();
  if (security) {
    const SecurityFiles files = security_files_for(security->dir, security->member, security->all_topics);
    // Fast DDS names no file when one is wrong ("Cannot create participant due to initialization
    // error"): check them first, so that the error says which file and why.
    check_security_files(files);
    apply_security(qos_, files);
    // Every topic protected: the permissions grant the team's partition only, so every endpoint
    // lives there (an endpoint in the default partition is denied).
    if (security->all_topics)
      partitions_.push_back(team_partition(security->team));  // as make-certs.sh grants
  }
  qos_.name(name);
  join();
  if (!participant_)
    throw std::runtime_error("cannot create the DDS participant on domain " + std::to_string(domain_id) +
                             " from " + profiles_path);
  if (!publisher_ || !subscriber_) {
    leave();
    throw std::runtime_error("cannot create the DDS publisher or subscriber");
  }
  const std::chrono::milliseconds threshold = stall_threshold(qos_);
  if (threshold.count() > 0) watch_ = std::thread([this, threshold] { watch_for_stalls(threshold); });
}

Participant::~Participant() {
  if (watch_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(watch_mutex_);
      stop_watch_ = true;
    }
    watch_wake_.notify_one();
    watch_.join();
  }
  leave();
}

void Participant::join() {
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(domain_id_), qos_);
  if (!participant_) return;
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  for (const std::string& partition : partitions_) {
    publisher_qos.partition().push_back(partition.c_str());
    subscriber_qos.partition().push_back(partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
}

void Participant::leave() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  topics_.clear();
}

void Participant::attach(ParticipantEntity& entity, ParticipantEntity::Kind kind) {
  std::lock_guard<std::recursive_mutex> lock(entities_mutex_);
  entities_.emplace_back(&entity, kind);
}

void Participant::detach(ParticipantEntity& entity) {
  std::lock_guard<std::recursive_mutex> lock(entities_mutex_);
  entities_.erase(
      std::remove_if(entities_.begin(), entities_.end(), [&](const auto& e) { return e.first == &entity; }),
      entities_.end());
}

bool Participant::rejoin() {
  std::lock_guard<std::recursive_mutex> lock(entities_mutex_);
  using Kind = ParticipantEntity::Kind;
  // Readers first: a callback under way may still write through a writer of this process.
  for (const Kind kind : {Kind::kReader, Kind::kWriter})
    for (auto& [entity, entity_kind] : entities_)
      if (entity_kind == kind && participant_) entity->release();
  leave();  // the peers that still hold this participant drop it now (it says so as it goes)
  join();
  if (!participant_ || !publisher_ || !subscriber_) {
    spdlog::error("cannot create the DDS participant on domain {} from {} again; trying again", domain_id_,
                  profiles_path_);
    leave();
    return false;
  }
  // Writers first: a reader's first callback may write.
  for (const Kind kind : {Kind::kWriter, Kind::kReader})
    for (auto& [entity, entity_kind] : entities_)
      if (entity_kind == kind) entity->recreate();
  ++rejoins_;
  return true;
}

std::chrono::milliseconds Participant::stall_threshold(const fdds::DomainParticipantQos& qos) {
  const auto& discovery = qos.wire_protocol().builtin.discovery_config;
  if (discovery.leaseDuration == eprosima::fastrtps::c_TimeInfinite) return std::chrono::milliseconds(0);
  const auto ms = [](const eprosima::fastrtps::Duration_t& d) {
    return std::chrono::milliseconds(static_cast<long long>(d.seconds) * 1000 + d.nanosec / 1000000);
  };
  // A peer drops this participant a lease after the last announcement it heard, which went out
  // up to one announcement period before the stall began. Never under 0.5 s: the watch itself
  // wakes every 0.1 s and a loaded machine delays it.
  return std::max(ms(discovery.leaseDuration) - ms(discovery.leaseDuration_announcementperiod),
                  std::chrono::milliseconds(500));
}

void Participant::watch_for_stalls(std::chrono::milliseconds threshold) {
  using Clock = std::chrono::steady_clock;  // runs on while the process is stopped
  constexpr auto kPeriod = std::chrono::milliseconds(100);
  std::unique_lock<std::mutex> lock(watch_mutex_);
  auto last = Clock::now();
  bool joined = true;
  while (!watch_wake_.wait_for(lock, kPeriod, [this] { return stop_watch_; })) {
    const auto now = Clock::now();
    const auto late = std::chrono::duration_cast<std::chrono::milliseconds>(now - last - kPeriod);
    last = now;
    if (joined && late < threshold) continue;
    lock.unlock();
    if (joined)
      spdlog::warn(
          "this process was stalled for {:.1f} s, longer than its peers wait for it ({:.1f} s): rejoining "
          "the DDS domain as a new participant",
          std::chrono::duration<double>(late).count(), std::chrono::duration<double>(threshold).count());
    joined = rejoin();
    if (joined) spdlog::info("rejoined DDS domain {}", domain_id_);
    lock.lock();
    last = Clock::now();
  }
}

fdds::Topic* Participant::create_topic(const std::string& name, const std::string& type_name) {
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create the DDS topic '" + name + "'");
  return topic;
}

}  // namespace ilm::dds
