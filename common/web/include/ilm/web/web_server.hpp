#pragma once
// One port serving a page and pushing updates to it (the monitor's live view, docs/web-view.md):
// HTTP GET of a fixed set of files, and WebSocket clients on one path, each sent what the
// `greeting` returns when it connects and then every broadcast(). Runs on a thread of its own.
//
// A client that falls behind loses updates instead of queueing them: broadcast() skips a client
// whose send queue holds more than max_queued_bytes, so a slow browser (or a laptop on a poor
// link) always shows the newest state a moment late rather than an ever older one.
//
//   ilm::web::WebServer server({"127.0.0.1", 8090}, {{"/", {"text/html", page}}}, "/live",
//                              [] { return std::vector<std::string>{field_json}; });
//   server.broadcast(state_json);   // from any thread

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ilm::web {

struct HttpAddress {
  std::string host = "127.0.0.1";  ///< an IPv4 address to bind ("0.0.0.0": every interface)
  int port = 8090;                 ///< 0: any free port (port() tells which)
};

/// "ADDRESS:PORT" (e.g. "127.0.0.1:8090") -> HttpAddress; throws std::invalid_argument naming
/// what is wrong (no colon, a port outside 0..65535, an address that is not IPv4 dotted quads).
HttpAddress parse_http_address(const std::string& text);

struct StaticFile {
  std::string content_type;  ///< "text/html; charset=utf-8", ...
  std::string body;
};

struct WebServerCounts {
  unsigned long long http_requests = 0, not_found = 0;
  unsigned long long clients_opened = 0;
  unsigned long long messages_sent = 0;
  /// Updates not sent to a client because its queue was full (it fell behind).
  unsigned long long dropped_for_slow_clients = 0;
};

class WebServer {
 public:
  using Greeting = std::function<std::vector<std::string>()>;
  /// Listens on `address` at once; throws std::runtime_error naming the address when it cannot
  /// (in use, not an address of this machine). `files` by request path ("/" for the page).
  WebServer(const HttpAddress& address, std::map<std::string, StaticFile> files, std::string websocket_path,
            Greeting greeting, std::size_t max_queued_bytes = 1 << 20);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// Sends `text` to every WebSocket client that keeps up (see above). Thread-safe.
  void broadcast(std::string text);
  int port() const;
  std::size_t clients() const;
  WebServerCounts counts() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ilm::web
