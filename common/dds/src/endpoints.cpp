#include "ilm/dds/endpoints.hpp"

#include <fastrtps/types/TypesBase.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

namespace ilm::dds {

using eprosima::fastrtps::types::ReturnCode_t;

fdds::DataWriterQos writer_qos_from_profile(Participant& participant, const std::string& profile) {
  fdds::DataWriterQos qos;
  if (participant.publisher()->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("no DataWriter profile '" + profile + "' in the DDS XML profiles");
  return qos;
}

fdds::DataReaderQos reader_qos_from_profile(Participant& participant, const std::string& profile) {
  fdds::DataReaderQos qos;
  if (participant.subscriber()->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("no DataReader profile '" + profile + "' in the DDS XML profiles");
  return qos;
}

fdds::DataReaderQos with_depth(fdds::DataReaderQos qos, int depth) {
  if (depth > 0) {
    qos.history().depth = depth;
    if (qos.resource_limits().max_samples_per_instance > 0 &&
        qos.resource_limits().max_samples_per_instance < depth)
      qos.resource_limits().max_samples_per_instance = depth;
  }
  return qos;
}

fdds::DataReader* create_reader_in(Participant& participant, fdds::TopicDescription* topic,
                                   const fdds::DataReaderQos& qos, fdds::DataReaderListener* listener,
                                   const std::string& partition) {
  if (partition.empty()) {
    if (!participant.subscriber()) return nullptr;
    return participant.subscriber()->create_datareader(topic, qos, listener);
  }
  fdds::DomainParticipant* domain = participant.get();
  if (!domain) return nullptr;
  fdds::SubscriberQos subscriber_qos = domain->get_default_subscriber_qos();
  subscriber_qos.partition().push_back(partition.c_str());
  fdds::Subscriber* subscriber = domain->create_subscriber(subscriber_qos);
  if (!subscriber) return nullptr;
  fdds::DataReader* reader = subscriber->create_datareader(topic, qos, listener);
  if (!reader) domain->delete_subscriber(subscriber);
  return reader;
}

void delete_reader_in(Participant& participant, fdds::DataReader* reader, const std::string& partition) {
  if (partition.empty()) {
    participant.subscriber()->delete_datareader(reader);
    return;
  }
  auto* subscriber = const_cast<fdds::Subscriber*>(reader->get_subscriber());
  subscriber->delete_datareader(reader);
  participant.get()->delete_subscriber(subscriber);
}

}  // namespace ilm::dds
