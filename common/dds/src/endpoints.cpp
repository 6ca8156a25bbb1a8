#include "ilm/dds/endpoints.hpp"

#include <fastrtps/types/TypesBase.h>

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

}  // namespace ilm::dds
