#pragma once
// The Foxglove WebSocket protocol, server side (subprotocol "foxglove.websocket.v1", the
// specification of github.com/foxglove/ws-protocol, docs/spec.md), so that Foxglove Studio or its
// open fork Lichtblick connects to a process and shows its channels: on connecting a client gets
// `serverInfo` and an `advertise` of every channel; it sends `subscribe` / `unsubscribe`; each
// message of a channel it subscribed to reaches it as a binary frame: opcode 0x01, the uint32
// subscription id, the uint64 log time [ns], then the payload, all little-endian. Channels carry
// JSON (`encoding` "json") under a JSON Schema (`schemaEncoding` "jsonschema"); a schema named as
// one of Foxglove's own (foxglove.PoseInFrame, foxglove.SceneUpdate) is drawn by its 3D panel.
//
// A malformed client message (not JSON, an unknown op, a subscription of a channel that does not
// exist or an id already in use) is answered with a `status` message and counted; it never ends
// the connection or the server.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ilm/web/web_server.hpp"

namespace ilm::web {

struct FoxgloveChannel {
  std::uint32_t id = 0;
  std::string topic;        ///< "/ilm/pose"
  std::string schema_name;  ///< "foxglove.PoseInFrame"
  std::string schema;       ///< the JSON Schema text
};

struct FoxgloveCounts {
  unsigned long long subscriptions = 0;  ///< taken since start
  unsigned long long malformed = 0;      ///< client messages refused
};

class FoxgloveServer {
 public:
  /// Called (on the server's thread) when a client subscribes to a channel: what it should get at
  /// once (a channel whose message does not change, such as the field); empty for nothing.
  using OnSubscribe = std::function<std::string(std::uint32_t channel)>;

  /// Listens at once; throws std::runtime_error naming the address when it cannot.
  FoxgloveServer(const HttpAddress& address, std::string name, std::vector<FoxgloveChannel> channels,
                 OnSubscribe on_subscribe = {});
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// True while some client subscribes to `channel` (so that the caller builds its message only then).
  bool subscribed(std::uint32_t channel) const;
  /// Sends `json` on `channel` to every client subscribed to it.
  void publish(std::uint32_t channel, std::uint64_t log_time_ns, const std::string& json);
  int port() const { return server_->port(); }
  FoxgloveCounts counts() const;

  /// The binary frame of one message (exposed for tests).
  static std::string message_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                                   const std::string& payload);

 private:
  std::vector<std::string> greet();
  void on_text(ClientId client, const std::string& text);
  void status(ClientId client, const std::string& message);

  std::string name_;
  std::vector<FoxgloveChannel> channels_;
  OnSubscribe on_subscribe_;
  mutable std::mutex mutex_;
  /// Per client: subscription id -> channel id.
  std::map<ClientId, std::map<std::uint32_t, std::uint32_t>> subscriptions_;
  FoxgloveCounts counts_;
  std::unique_ptr<WebServer> server_;  // last: stopped first, so no callback outlives the rest
};

}  // namespace ilm::web
