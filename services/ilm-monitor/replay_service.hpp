#pragma once
// ilm-monitor --replay: a recorded run in the live view (replay_player.hpp feeding web_view.hpp),
// with the page's play, pause and time slider, instead of watching DDS. Nothing is recorded or
// reported: the run folder already holds that.

#include <memory>
#include <string>

#include "ilm/core/model/field_map.hpp"
#include "ilm/dds/service.hpp"
#include "monitor_service.hpp"
#include "replay_player.hpp"
#include "web_view.hpp"

namespace ilm {

class ReplayService : public dds::ServiceApplication {
 public:
  /// Throws std::runtime_error naming the recording when it cannot be read, and when neither
  /// --http nor --foxglove would show it.
  ReplayService(const std::string& path, const FieldMap& field, const MonitorOptions& options,
                const std::string& robot_id);
  ~ReplayService() override;

 private:
  ReplayPlayer player_;
  std::unique_ptr<WebView> view_;
};

}  // namespace ilm
