#include "ilm/dds/participant.hpp"

#include <fastrtps/types/TypesBase.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <stdexcept>

namespace ilm::dds {

using eprosima::fastrtps::types::ReturnCode_t;

std::string default_profiles_path() {
  return ILM_DEFAULT_DDS_PROFILES;
}

Participant::Participant(int domain_id, const std::string& profiles_path, const std::string& name,
                         const std::string& participant_profile) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profiles_path) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(profiles_path + ": cannot load the DDS XML profiles");
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(profiles_path + ": no participant profile '" + participant_profile + "'");
  qos.name(name);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id), qos);
  if (!participant_)
    throw std::runtime_error("cannot create the DDS participant on domain " + std::to_string(domain_id) +
                             " from " + profiles_path);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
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
