#pragma once
// ilm-monitor as a service of the shared skeleton (ilm/dds/service.hpp): the app recording into
// the run folder, the live view once a second, and at the stop the report, the figure and the
// summary lines on stdout. The monitor publishes no health of its own: it is the one reading it.

#include <memory>
#include <string>

#include "ilm/core/model/field_map.hpp"
#include "ilm/dds/mcap_recorder.hpp"
#include "ilm/dds/service.hpp"
#include "live_view.hpp"
#include "monitor_app.hpp"
#include "web_view.hpp"

namespace ilm {

/// ilm-monitor's own options, beside the shared ones.
struct MonitorOptions {
  std::string out_dir = ".";  ///< run folder for report.json, log.jsonl, trajectory.png
  std::string field_path;     ///< field YAML for the figure; empty: RoboCup AdultSize
  std::string team;           ///< team whose robots to watch on team/pose; empty: none
  bool no_live = false;       ///< no periodic status
  std::string mcap_path;      ///< every topic recorded here; empty: <out_dir>/run.mcap
  bool no_mcap = false;       ///< record no MCAP file
  /// The live view's ADDRESS:PORT (web_view.hpp); empty: none. A port in use is a warning, not a
  /// failure: a second monitor on one laptop still records and reports.
  std::string http = "127.0.0.1:8090";
};

class MonitorService : public dds::ServiceApplication {
 public:
  /// `field`: the one of --field (for the figure and the live view), loaded before the
  /// participant existed.
  MonitorService(dds::Participant& participant, const MonitorOptions& options, const FieldMap& field,
                 const std::string& robot_id, int domain);
  /// Writes the report first: it is what a SIGTERM within 2 s must still leave behind.
  void stop() override;

 private:
  /// The teammates' ages once a second, for the view and max_age_s.
  bool tick() override;

  MonitorOptions options_;
  FieldDimensions field_;
  std::string report_path_, log_path_, figure_path_;
  MonitorConfig config_;
  LiveView view_;
  MonitorApp app_;
  std::unique_ptr<dds::McapRecorder> recorder_;  // every topic as on the wire (ilm/dds/mcap_recorder.hpp)
  std::unique_ptr<WebView> web_;                 // --http; null without (or when its port was taken)
};

}  // namespace ilm
