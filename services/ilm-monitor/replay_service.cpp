#include "replay_service.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace ilm {

ReplayService::ReplayService(const std::string& path, const FieldMap& field, const MonitorOptions& options,
                             const std::string& robot_id)
    : player_(path) {
  if (options.http.empty() && options.foxglove.empty())
    throw std::runtime_error("--replay needs --http or --foxglove: nothing would show the run");
  WebViewConfig config;
  if (!options.http.empty()) config.page = web::parse_http_address(options.http);
  if (!options.foxglove.empty()) config.foxglove = web::parse_http_address(options.foxglove);
  config.robot_id = robot_id;
  config.clock = [this] { return player_.time(); };
  config.replay_status = [this] { return player_.status(); };
  config.on_request = [this](const nlohmann::json& request) { player_.request(request); };
  view_ = std::make_unique<WebView>(nullptr, field, config);
  player_.start(*view_, /*paused=*/false);
  spdlog::info(
      "replaying {}: {} samples over {:.1f} s (robot '{}'){}", replay_file(path), player_.samples(),
      player_.end_time() - player_.start_time(), robot_id,
      player_.malformed() ? fmt::format(", {} messages skipped", player_.malformed()) : std::string());
}

ReplayService::~ReplayService() {
  player_.stop();  // no sample fed into a view that is going
  view_.reset();
}

}  // namespace ilm
