#pragma once
// The discovery server as an application of the service skeleton (ilm/dds/service.hpp): a
// participant of its own kind (a server, not a client), kept until a signal.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <string>

#include "ilm/dds/service.hpp"

namespace ilm {

class DiscoveryServer : public dds::ServiceApplication {
 public:
  /// The server on ILM_DDS_ADDRESS:`port`, from the participant profile of `profiles`. Throws
  /// std::runtime_error without ILM_DDS_ADDRESS or when Fast DDS refuses it.
  DiscoveryServer(int domain, const std::string& profiles, int port);
  ~DiscoveryServer() override;
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

 private:
  eprosima::fastdds::dds::DomainParticipant* server_ = nullptr;
};

}  // namespace ilm
