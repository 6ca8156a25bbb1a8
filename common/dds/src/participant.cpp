#include "ilm/dds/participant.hpp"

#include <fastrtps/types/TypesBase.h>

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
                         const std::string& participant_profile) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = load_participant_qos(profiles_path, participant_profile);
  apply_host_network(qos, host_network_from_environment(), profiles_path);
  const std::optional<SecuritySettings> security = security_from_environment();
  if (security) {
    const SecurityFiles files = security_files_for(security->dir, security->member, security->all_topics);
    // Fast DDS names no file when one is wrong ("Cannot create participant due to initialization
    // error"): check them first, so that the error says which file and why.
    check_security_files(files);
    apply_security(qos, files);
  }
  qos.name(name);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id), qos);
  if (!participant_)
    throw std::runtime_error("cannot create the DDS participant on domain " + std::to_string(domain_id) +
                             " from " + profiles_path);
  // Every topic protected: the permissions grant the team's partition only, so every endpoint
  // lives there (an endpoint in the default partition is denied).
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (security && security->all_topics) {
    const std::string partition = team_partition(security->team);  // as make-certs.sh grants
    publisher_qos.partition().push_back(partition.c_str());
    subscriber_qos.partition().push_back(partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create the DDS publisher or subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::create_topic(const std::string& name, const std::string& type_name) {
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create the DDS topic '" + name + "'");
  return topic;
}

}  // namespace ilm::dds
