#include "ilm/web/web_server.hpp"

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace ilm::web {
namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

}  // namespace

HttpAddress parse_http_address(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("'" + text + "': expected ADDRESS:PORT, e.g. 127.0.0.1:8090");
  HttpAddress a;
  a.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 || std::stoi(port) > 65535)
    throw std::invalid_argument("'" + text + "': the port must be a number in 0..65535");
  a.port = std::stoi(port);
  asio::error_code ec;
  asio::ip::make_address_v4(a.host, ec);
  if (ec) throw std::invalid_argument("'" + text + "': '" + a.host + "' is not an IPv4 address");
  return a;
}

class WebServer::Impl {
 public:
  Impl(const HttpAddress& address, std::map<std::string, StaticFile> files, std::string websocket_path,
       Greeting greeting, std::size_t max_queued_bytes)
      : files_(std::move(files)),
        websocket_path_(std::move(websocket_path)),
        greeting_(std::move(greeting)),
        max_queued_(max_queued_bytes) {
    server_.clear_access_channels(websocketpp::log::alevel::all);
    server_.clear_error_channels(websocketpp::log::elevel::all);
    server_.init_asio();
    server_.set_reuse_addr(true);
    server_.set_http_handler([this](Handle h) { on_http(h); });
    server_.set_validate_handler(
        [this](Handle h) { return server_.get_con_from_hdl(h)->get_resource() == websocket_path_; });
    server_.set_open_handler([this](Handle h) { on_open(h); });
    server_.set_close_handler([this](Handle h) { forget(h); });
    server_.set_fail_handler([this](Handle h) { forget(h); });
    asio::error_code ec;
    const asio::ip::address_v4 host = asio::ip::make_address_v4(address.host, ec);
    if (!ec) server_.listen(asio::ip::tcp::endpoint(host, static_cast<unsigned short>(address.port)), ec);
    if (ec)
      throw std::runtime_error("cannot serve on " + address.host + ":" + std::to_string(address.port) + ": " +
                               ec.message());
    server_.start_accept(ec);
    if (ec) throw std::runtime_error("cannot accept on " + address.host + ": " + ec.message());
    websocketpp::lib::asio::error_code endpoint_error;
    port_ = server_.get_local_endpoint(endpoint_error).port();
    thread_ = std::thread([this] { server_.run(); });
  }

  ~Impl() {
    // Everything below runs on the server's thread, so no handler races the shutdown.
    asio::post(server_.get_io_service(), [this] {
      websocketpp::lib::error_code ignored;
      server_.stop_listening(ignored);
      for (const Handle& h : clients_) server_.close(h, websocketpp::close::status::going_away, "", ignored);
      clients_.clear();
    });
    // Closing handshakes get a moment; stop() ends whatever is left.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    server_.stop();
    thread_.join();
  }

  void broadcast(std::string text) {
    asio::post(server_.get_io_service(), [this, text = std::move(text)] {
      for (const Handle& h : clients_) {
        websocketpp::lib::error_code ec;
        Server::connection_ptr c = server_.get_con_from_hdl(h, ec);
        if (ec) continue;
        if (c->get_buffered_amount() > max_queued_) {
          ++counts_.dropped_for_slow_clients;
          continue;
        }
        if (!c->send(text, websocketpp::frame::opcode::text)) ++counts_.messages_sent;
      }
      publish_counts();
    });
  }

  int port() const { return port_; }
  std::size_t clients() const {
    std::lock_guard<std::mutex> lock(counts_mutex_);
    return client_count_;
  }
  WebServerCounts counts() const {
    std::lock_guard<std::mutex> lock(counts_mutex_);
    return published_counts_;
  }

 private:
  void on_http(Handle h) {
    Server::connection_ptr c = server_.get_con_from_hdl(h);
    ++counts_.http_requests;
    std::string path = c->get_resource();
    if (const std::size_t query = path.find('?'); query != std::string::npos) path.resize(query);
    const auto it = files_.find(path);
    if (it == files_.end() || c->get_request().get_method() != "GET") {
      ++counts_.not_found;
      c->set_status(websocketpp::http::status_code::not_found);
      c->set_body("not found\n");
    } else {
      c->set_status(websocketpp::http::status_code::ok);
      c->append_header("Content-Type", it->second.content_type);
      c->append_header("Cache-Control", "no-store");
      c->set_body(it->second.body);
    }
    publish_counts();
  }

  void forget(Handle h) {
    clients_.erase(h);
    publish_counts();
  }

  void on_open(Handle h) {
    clients_.insert(h);
    ++counts_.clients_opened;
    if (greeting_) {
      websocketpp::lib::error_code ec;
      for (const std::string& message : greeting_())
        server_.send(h, message, websocketpp::frame::opcode::text, ec);
    }
    publish_counts();
  }

  // The counters live on the server's thread; a copy for the other threads after each change
  // (and after every broadcast, cheaply enough at a few dozen a second).
  void publish_counts() {
    std::lock_guard<std::mutex> lock(counts_mutex_);
    published_counts_ = counts_;
    client_count_ = clients_.size();
  }

  Server server_;
  std::map<std::string, StaticFile> files_;
  std::string websocket_path_;
  Greeting greeting_;
  std::size_t max_queued_;
  std::set<Handle, std::owner_less<Handle>> clients_;  // on the server's thread only
  WebServerCounts counts_;                             // on the server's thread only
  mutable std::mutex counts_mutex_;
  WebServerCounts published_counts_;
  std::size_t client_count_ = 0;
  int port_ = 0;
  std::thread thread_;
};

WebServer::WebServer(const HttpAddress& address, std::map<std::string, StaticFile> files,
                     std::string websocket_path, Greeting greeting, std::size_t max_queued_bytes)
    : impl_(std::make_unique<Impl>(address, std::move(files), std::move(websocket_path), std::move(greeting),
                                   max_queued_bytes)) {}

WebServer::~WebServer() = default;

void WebServer::broadcast(std::string text) {
  impl_->broadcast(std::move(text));
}
int WebServer::port() const {
  return impl_->port();
}
std::size_t WebServer::clients() const {
  return impl_->clients();
}
WebServerCounts WebServer::counts() const {
  return impl_->counts();
}

}  // namespace ilm::web
