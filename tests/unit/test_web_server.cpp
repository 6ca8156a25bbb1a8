// The live view's server (ilm/web/web_server.hpp) with plain sockets as its clients: it serves its
// files and refuses other paths, greets a WebSocket client with what the page needs first, and a
// client that stops reading loses updates instead of making the server queue them without end.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "ilm/web/web_server.hpp"

namespace ilm::web {
namespace {

using namespace std::chrono_literals;

/// A TCP connection to 127.0.0.1:port.
class Client {
 public:
  explicit Client(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    timeval timeout{2, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  }
  ~Client() { ::close(fd_); }
  bool connected() const { return connected_; }
  void send(const std::string& text) {
    EXPECT_EQ(::send(fd_, text.data(), text.size(), 0), static_cast<ssize_t>(text.size()));
  }
  /// Reads until `needle` arrived (or 2 s without data); everything read so far.
  std::string read_until(const std::string& needle) {
    char buffer[4096];
    while (received_.find(needle) == std::string::npos) {
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      received_.append(buffer, static_cast<std::size_t>(n));
    }
    return received_;
  }

 private:
  int fd_;
  bool connected_ = false;
  std::string received_;
};

std::string get(int port, const std::string& path) {
  Client c(port);
  c.send("GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  return c.read_until("\r\n\r\n<never>");
}

const char* kUpgrade =
    "GET /live HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";

TEST(WebServer, ServesItsFilesAndRefusesOtherPaths) {
  WebServer server({"127.0.0.1", 0},
                   {{"/", {"text/html", "<p>page</p>"}}, {"/a.js", {"text/javascript", "x=1"}}}, "/live", {});
  ASSERT_GT(server.port(), 0);
  const std::string page = get(server.port(), "/");
  EXPECT_NE(page.find("200 OK"), std::string::npos) << page;
  EXPECT_NE(page.find("Content-Type: text/html"), std::string::npos) << page;
  EXPECT_NE(page.find("<p>page</p>"), std::string::npos) << page;
  EXPECT_NE(get(server.port(), "/a.js?v=2").find("x=1"), std::string::npos);
  EXPECT_NE(get(server.port(), "/secret").find("404"), std::string::npos);
  EXPECT_NE(get(server.port(), "/../etc/passwd").find("404"), std::string::npos);
  EXPECT_EQ(server.counts().not_found, 2u);
}

TEST(WebServer, GreetsAWebSocketClientAndRefusesOtherWebSocketPaths) {
  WebServer server({"127.0.0.1", 0}, {}, "/live", [] { return std::vector<std::string>{"hello-field"}; });
  Client c(server.port());
  c.send(kUpgrade);
  const std::string answer = c.read_until("hello-field");
  // RFC 6455's own example key and its accept value.
  EXPECT_NE(answer.find("101 Switching Protocols"), std::string::npos) << answer;
  EXPECT_NE(answer.find("s3pPLMBiTxaQ9kYGzzhZRbK+xOo="), std::string::npos) << answer;
  EXPECT_NE(answer.find("hello-field"), std::string::npos);
  Client other(server.port());
  std::string upgrade_elsewhere = kUpgrade;
  upgrade_elsewhere.replace(upgrade_elsewhere.find("/live"), 5, "/other");
  other.send(upgrade_elsewhere);
  EXPECT_EQ(other.read_until("101 Switching").find("101 Switching"), std::string::npos);
}

TEST(WebServer, AClientThatStopsReadingLosesUpdatesInsteadOfQueueingThem) {
  constexpr std::size_t kLimit = 256 * 1024;
  WebServer server({"127.0.0.1", 0}, {{"/", {"text/html", "ok"}}}, "/live", {}, kLimit);
  Client slow(server.port());
  slow.send(kUpgrade);
  slow.read_until("\r\n\r\n");
  for (int k = 0; k < 100 && server.clients() == 0; ++k) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(server.clients(), 1u);
  // 400 updates of 100 kB (40 MB) to a client that reads none: more than the socket buffers hold.
  const std::string update(100 * 1024, 'u');
  for (int k = 0; k < 400; ++k) server.broadcast(update);
  for (int k = 0; k < 200 && server.counts().messages_sent + server.counts().dropped_for_slow_clients < 400;
       ++k)
    std::this_thread::sleep_for(10ms);
  const WebServerCounts counts = server.counts();
  std::printf("a client reading nothing: %llu updates queued or sent, %llu dropped\n", counts.messages_sent,
              counts.dropped_for_slow_clients);
  EXPECT_GT(counts.dropped_for_slow_clients, 200u);
  EXPECT_LT(counts.messages_sent, 200u);
  // The server still answers everyone else.
  EXPECT_NE(get(server.port(), "/").find("200 OK"), std::string::npos);
}

TEST(WebServer, AnAddressInUseOrNotOfThisMachineIsAClearError) {
  WebServer first({"127.0.0.1", 0}, {}, "/live", {});
  try {
    WebServer second({"127.0.0.1", first.port()}, {}, "/live", {});
    FAIL() << "a second server on one port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(WebServer({"192.0.2.1", 0}, {}, "/live", {}), std::runtime_error);  // TEST-NET-1: not ours
}

TEST(WebServer, ParsesAddressAndPortAndNamesWhatIsWrong) {
  const HttpAddress a = parse_http_address("127.0.0.1:8090");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8090);
  EXPECT_EQ(parse_http_address("0.0.0.0:0").port, 0);
  for (const char* bad : {"8090", "127.0.0.1", "127.0.0.1:", ":8090", "127.0.0.1:70000", "127.0.0.1:80a",
                          "localhost:8090", "300.1.1.1:80"})
    EXPECT_THROW(parse_http_address(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace ilm::web
