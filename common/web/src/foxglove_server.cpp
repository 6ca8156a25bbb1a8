#include "ilm/web/foxglove_server.hpp"

#include <nlohmann/json.hpp>

namespace ilm::web {
namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kMessageDataOpcode = 0x01;

void put_le(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

}  // namespace

std::string FoxgloveServer::message_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                                          const std::string& payload) {
  std::string frame;
  frame.reserve(13 + payload.size());
  frame.push_back(static_cast<char>(kMessageDataOpcode));
  put_le(frame, subscription, 4);
  put_le(frame, log_time_ns, 8);
  frame += payload;
  return frame;
}

FoxgloveServer::FoxgloveServer(const HttpAddress& address, std::string name,
                               std::vector<FoxgloveChannel> channels, OnSubscribe on_subscribe)
    : name_(std::move(name)), channels_(std::move(channels)), on_subscribe_(std::move(on_subscribe)) {
  WebSocketEndpoint endpoint;
  endpoint.path = "/";
  endpoint.subprotocol = kSubprotocol;
  endpoint.on_open = [this](ClientId) { return greet(); };
  endpoint.on_text = [this](ClientId client, const std::string& text) { on_text(client, text); };
  endpoint.on_close = [this](ClientId client) {
    std::lock_guard<std::mutex> lock(mutex_);
    subscriptions_.erase(client);
  };
  server_ = std::make_unique<WebServer>(address, std::map<std::string, StaticFile>{}, endpoint);
}

FoxgloveServer::~FoxgloveServer() {
  server_.reset();
}

std::vector<std::string> FoxgloveServer::greet() {
  nlohmann::json channels = nlohmann::json::array();
  for (const FoxgloveChannel& c : channels_)
    channels.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", "json"},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", "jsonschema"}});
  return {nlohmann::json{{"op", "serverInfo"},
                         {"name", name_},
                         {"capabilities", nlohmann::json::array()},
                         {"supportedEncodings", nlohmann::json::array()},
                         {"metadata", nlohmann::json::object()}}
              .dump(),
          nlohmann::json{{"op", "advertise"}, {"channels", channels}}.dump()};
}

void FoxgloveServer::status(ClientId client, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.malformed;
  }
  // level 1: warning (spec: 0 info, 1 warning, 2 error)
  server_->send(client, nlohmann::json{{"op", "status"}, {"level", 1}, {"message", message}}.dump(), false);
}

void FoxgloveServer::on_text(ClientId client, const std::string& text) {
  const nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
  if (m.is_discarded() || !m.is_object() || !m.contains("op") || !m["op"].is_string())
    return status(client, "not a JSON object with an op");
  const std::string op = m["op"];
  if (op == "subscribe") {
    if (!m.contains("subscriptions") || !m["subscriptions"].is_array())
      return status(client, "subscribe without subscriptions");
    for (const nlohmann::json& s : m["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
          !s["channelId"].is_number_unsigned()) {
        status(client, "a subscription needs an unsigned id and channelId");
        continue;
      }
      const auto id = s["id"].get<std::uint32_t>();
      const auto channel = s["channelId"].get<std::uint32_t>();
      bool known = false;
      for (const FoxgloveChannel& c : channels_) known |= c.id == channel;
      if (!known) {
        status(client, "no channel " + std::to_string(channel));
        continue;
      }
      bool taken = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        auto& mine = subscriptions_[client];
        taken = mine.count(id) > 0;
        if (!taken) {
          mine[id] = channel;
          ++counts_.subscriptions;
        }
      }
      if (taken) {
        status(client, "subscription id " + std::to_string(id) + " already in use");
        continue;
      }
      if (on_subscribe_) {
        const std::string now = on_subscribe_(channel);
        if (!now.empty()) server_->send(client, message_frame(id, 0, now), true);
      }
    }
  } else if (op == "unsubscribe") {
    if (!m.contains("subscriptionIds") || !m["subscriptionIds"].is_array())
      return status(client, "unsubscribe without subscriptionIds");
    std::lock_guard<std::mutex> lock(mutex_);
    auto& mine = subscriptions_[client];
    for (const nlohmann::json& id : m["subscriptionIds"])
      if (id.is_number_unsigned()) mine.erase(id.get<std::uint32_t>());
  } else {
    status(client, "unsupported op '" + op + "'");
  }
}

bool FoxgloveServer::subscribed(std::uint32_t channel) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [client, mine] : subscriptions_)
    for (const auto& [id, c] : mine)
      if (c == channel) return true;
  return false;
}

void FoxgloveServer::publish(std::uint32_t channel, std::uint64_t log_time_ns, const std::string& json) {
  std::vector<std::pair<ClientId, std::uint32_t>> targets;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [client, mine] : subscriptions_)
      for (const auto& [id, c] : mine)
        if (c == channel) targets.emplace_back(client, id);
  }
  for (const auto& [client, id] : targets) server_->send(client, message_frame(id, log_time_ns, json), true);
}

FoxgloveCounts FoxgloveServer::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

}  // namespace ilm::web
