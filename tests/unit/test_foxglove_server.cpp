// The Foxglove WebSocket protocol's server side (ilm/web/foxglove_server.hpp) at the byte level,
// with a plain socket as its client (Foxglove's own client library reads it in test_web_view):
// the subprotocol is required and selected, a client is greeted with serverInfo and an advertise
// of every channel, and a message frame is laid out as the specification says.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <string>

#include "ilm/web/foxglove_server.hpp"

namespace ilm::web {
namespace {

/// Connects to 127.0.0.1:port, sends `request`, and reads until `needle` arrived (or 2 s pass).
std::string exchange(int port, const std::string& request, const std::string& needle) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval timeout{2, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  std::string received;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
    char buffer[4096];
    while (received.find(needle) == std::string::npos) {
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      received.append(buffer, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return received;
}

std::string upgrade(const std::string& subprotocol_header) {
  return "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
         subprotocol_header + "\r\n";
}

std::vector<FoxgloveChannel> two_channels() {
  return {{1, "/ilm/pose", "foxglove.PoseInFrame", R"({"type":"object"})"},
          {2, "/ilm/field", "foxglove.SceneUpdate", R"({"type":"object"})"}};
}

TEST(FoxgloveServer, AMessageFrameIsOpcodeSubscriptionLogTimeAndPayloadLittleEndian) {
  const std::string frame = FoxgloveServer::message_frame(0x01020304u, 0x1122334455667788ull, "{}");
  ASSERT_EQ(frame.size(), 1u + 4u + 8u + 2u);
  const auto byte = [&](std::size_t i) {
    return static_cast<unsigned>(static_cast<unsigned char>(frame[i]));
  };
  EXPECT_EQ(byte(0), 0x01u);  // MESSAGE_DATA
  EXPECT_EQ(byte(1), 0x04u);
  EXPECT_EQ(byte(4), 0x01u);
  EXPECT_EQ(byte(5), 0x88u);
  EXPECT_EQ(byte(12), 0x11u);
  EXPECT_EQ(frame.substr(13), "{}");
}

TEST(FoxgloveServer, GreetsAClientOfferingItsSubprotocolWithServerInfoAndEveryChannel) {
  FoxgloveServer server({"127.0.0.1", 0}, "test server", two_channels());
  const std::string answer =
      exchange(server.port(), upgrade("Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n"), "/ilm/field");
  EXPECT_NE(answer.find("101 Switching Protocols"), std::string::npos) << answer;
  EXPECT_NE(answer.find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos) << answer;
  // The server's text frames (unmasked, FIN + text opcode 0x81), each one JSON object.
  std::vector<nlohmann::json> messages;
  for (std::size_t at = answer.find("\r\n\r\n") + 4; at + 2 <= answer.size();) {
    ASSERT_EQ(static_cast<unsigned char>(answer[at]), 0x81u);
    std::size_t length = static_cast<unsigned char>(answer[at + 1]) & 0x7f, header = 2;
    if (length == 126) {
      length = (static_cast<std::size_t>(static_cast<unsigned char>(answer[at + 2])) << 8) |
               static_cast<unsigned char>(answer[at + 3]);
      header = 4;
    }
    if (at + header + length > answer.size()) break;
    messages.push_back(nlohmann::json::parse(answer.substr(at + header, length)));
    at += header + length;
  }
  ASSERT_EQ(messages.size(), 2u) << answer;
  EXPECT_EQ(messages[0]["op"], "serverInfo");
  EXPECT_EQ(messages[0]["name"], "test server");
  EXPECT_EQ(messages[1]["op"], "advertise");
  ASSERT_EQ(messages[1]["channels"].size(), 2u);
  EXPECT_EQ(messages[1]["channels"][0]["topic"], "/ilm/pose");
  EXPECT_EQ(messages[1]["channels"][0]["encoding"], "json");
  EXPECT_EQ(messages[1]["channels"][0]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(messages[1]["channels"][1]["schemaName"], "foxglove.SceneUpdate");
  EXPECT_FALSE(server.subscribed(1));  // nobody subscribed yet: nothing to build
}

TEST(FoxgloveServer, RefusesAClientThatDoesNotOfferTheSubprotocol) {
  FoxgloveServer server({"127.0.0.1", 0}, "test server", two_channels());
  EXPECT_EQ(exchange(server.port(), upgrade(""), "101").find("101 Switching"), std::string::npos);
  EXPECT_EQ(
      exchange(server.port(), upgrade("Sec-WebSocket-Protocol: other.v1\r\n"), "101").find("101 Switching"),
      std::string::npos);
}

}  // namespace
}  // namespace ilm::web
