#pragma once
// ilm-perception as a service of the shared skeleton (ilm/dds/service.hpp): the app filtering
// `detections`, with `health` once a second.

#include "ilm/dds/service.hpp"
#include "perception_app.hpp"

namespace ilm {

class PerceptionService : public dds::ServiceApplication {
 public:
  PerceptionService(dds::Participant& participant, const DetectionFilterConfig& filter,
                    const PerceptionAppConfig& config);
  void stop() override;

 private:
  void publish_health() override { app_.publish_health(msg::HEALTH_OK, "running"); }

  PerceptionApp app_;
};

}  // namespace ilm
