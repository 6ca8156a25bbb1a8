// ilm_mcap's writer against a reader that is not ours: tools/mcap-check/check_mcap.mjs runs
// @mcap/core (the MCAP project's own TypeScript library) over the file, as a stream with every CRC
// checked and through the summary's indexes, and the test compares what it read with what was
// written, message by message. deploy/setup.sh installs Node.js and the package (npm ci).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "ilm/mcap/mcap_writer.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

struct Written {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::vector<std::uint8_t> data;
};

std::string hex(const std::vector<std::uint8_t>& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (const std::uint8_t b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

/// Runs the outside reader; its JSON, or a failure with what it printed.
nlohmann::json read_outside(const std::string& file) {
  const std::string command =
      "node " + std::string(ILM_SOURCE_DIR) + "/tools/mcap-check/check_mcap.mjs '" + file + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run node");
  std::string output;
  char buffer[65536];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
  const int status = pclose(pipe);
  if (status != 0)
    throw std::runtime_error("check_mcap.mjs failed (" + std::to_string(status) + "): " + output);
  return nlohmann::json::parse(output);
}

void expect_messages(const nlohmann::json& seen, const std::vector<Written>& written,
                     const std::string& how) {
  ASSERT_EQ(seen.size(), written.size()) << how;
  for (std::size_t i = 0; i < written.size(); ++i) {
    const nlohmann::json& m = seen[i];
    ASSERT_EQ(m["channel"].get<int>(), written[i].channel) << how << " message " << i;
    ASSERT_EQ(m["sequence"].get<std::uint32_t>(), written[i].sequence) << how << " message " << i;
    ASSERT_EQ(m["logTime"].get<std::string>(), std::to_string(written[i].log_time))
        << how << " message " << i;
    ASSERT_EQ(m["data"].get<std::string>(), hex(written[i].data)) << how << " message " << i;
  }
}

TEST(McapWriter, AnOutsideReaderReadsEveryMessageThroughTheStreamAndTheIndexesWithEveryCrcChecked) {
  const TempDir dir;
  const std::string file = dir.path("run.mcap");
  std::vector<Written> written;
  {
    mcap::WriterOptions options;
    options.chunk_size = 4096;  // many chunks, so the indexes have work to do
    mcap::Writer writer(file, options);
    const std::uint16_t idl = writer.add_schema("ilm_msgs::FusedState", "omgidl",
                                                "module ilm_msgs { struct FusedState { double x; }; };");
    const std::uint16_t ros = writer.add_schema("geometry_msgs/msg/PoseWithCovarianceStamped", "ros2msg",
                                                "std_msgs/Header header\n");
    const std::uint16_t fused = writer.add_channel(idl, "fused_state", "cdr", {{"qos", "reliable"}});
    const std::uint16_t pose = writer.add_channel(ros, "/ilm/pose", "cdr");
    const std::uint16_t health = writer.add_channel(idl, "health", "cdr", {{"a", "1"}, {"b", "two"}});
    std::mt19937 rng(20261225);
    std::uniform_int_distribution<int> byte(0, 255), length(0, 300), which(0, 2);
    const std::uint16_t channels[] = {fused, pose, health};
    std::uint32_t sequence[3] = {0, 0, 0};
    std::uint64_t t = 1'766'620'800'000'000'000ULL;  // 2025-12-25 in ns: full 64-bit times
    for (int i = 0; i < 2500; ++i) {
      const int c = which(rng);
      Written w{channels[c], ++sequence[c], t += 1'000'000ULL + static_cast<std::uint64_t>(byte(rng)), {}};
      w.data.resize(static_cast<std::size_t>(length(rng)));
      for (std::uint8_t& b : w.data) b = static_cast<std::uint8_t>(byte(rng));
      writer.write(w.channel, w.sequence, w.log_time, w.log_time - 500, w.data);
      written.push_back(std::move(w));
    }
    writer.close();
    EXPECT_EQ(writer.message_count(), 2500u);
  }
  const nlohmann::json seen = read_outside(file);
  expect_messages(seen["stream"]["messages"], written, "stream");
  expect_messages(seen["indexed"]["messages"], written, "indexed");  // log-time order: as written
  const nlohmann::json& stream_records = seen["stream"]["opcodes"];
  EXPECT_EQ(stream_records["Header"], 1);
  EXPECT_EQ(stream_records["DataEnd"], 1);
  EXPECT_EQ(stream_records["Footer"], 1);
  EXPECT_EQ(stream_records["Statistics"], 1);
  const int chunks = seen["indexed"]["chunks"];
  std::printf("@mcap/core read 2500 messages on 3 channels in %d chunks\n", chunks);
  EXPECT_GT(chunks, 50);  // 2500 messages of 150 bytes on average in 4 KiB chunks
  EXPECT_EQ(stream_records["ChunkIndex"], chunks);
  const nlohmann::json& stats = seen["indexed"]["statistics"];
  EXPECT_EQ(stats["messageCount"], "2500");
  EXPECT_EQ(stats["chunkCount"], chunks);
  EXPECT_EQ(stats["channelCount"], 3);
  EXPECT_EQ(stats["schemaCount"], 2);
  EXPECT_EQ(stats["messageStartTime"], std::to_string(written.front().log_time));
  EXPECT_EQ(stats["messageEndTime"], std::to_string(written.back().log_time));
  const nlohmann::json& channels = seen["indexed"]["channels"];
  ASSERT_EQ(channels.size(), 3u);
  EXPECT_EQ(channels[0]["topic"], "fused_state");
  EXPECT_EQ(channels[0]["schema"], "ilm_msgs::FusedState");
  EXPECT_EQ(channels[0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(channels[0]["messageEncoding"], "cdr");
  EXPECT_EQ(channels[0]["metadata"]["qos"], "reliable");
  EXPECT_EQ(channels[1]["topic"], "/ilm/pose");
  EXPECT_EQ(channels[1]["schemaEncoding"], "ros2msg");
  EXPECT_EQ(channels[2]["metadata"]["b"], "two");
  EXPECT_EQ(seen["indexed"]["header"]["library"], "ilm");
}

TEST(McapWriter, AFileWithoutMessagesIsValidAndTheDestructorCloses) {
  const TempDir dir;
  const std::string file = dir.path("empty.mcap");
  {
    mcap::Writer writer(file);
    writer.add_channel(writer.add_schema("s", "omgidl", "struct S { long a; };"), "topic", "cdr");
  }  // no close(): the destructor writes the summary
  const nlohmann::json seen = read_outside(file);
  EXPECT_TRUE(seen["stream"]["messages"].empty());
  EXPECT_EQ(seen["indexed"]["channels"].size(), 1u);
  EXPECT_EQ(seen["indexed"]["statistics"]["messageCount"], "0");
}

TEST(McapWriter, TheOutsideReaderCatchesOneFlippedByte) {
  // The checks above can fail: one bit of one message's bytes flipped breaks the chunk's CRC.
  const TempDir dir;
  const std::string file = dir.path("flipped.mcap");
  {
    mcap::Writer writer(file);
    const std::uint16_t c =
        writer.add_channel(writer.add_schema("s", "omgidl", "struct S { long a; };"), "t", "cdr");
    const std::vector<std::uint8_t> data(64, 0x5a);
    for (std::uint32_t i = 1; i <= 10; ++i) writer.write(c, i, 1000 * i, 1000 * i, data);
  }
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t at = bytes.find(std::string(64, '\x5a'));
  ASSERT_NE(at, std::string::npos);
  f.seekp(static_cast<std::streamoff>(at + 10));
  f.put(static_cast<char>(0x5b));
  f.close();
  try {
    read_outside(file);
    ADD_FAILURE() << "a corrupted file passed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
}

TEST(McapWriter, MisuseIsRefusedNamingWhat) {
  const TempDir dir;
  EXPECT_THROW(mcap::Writer(dir.path("no/such/dir/x.mcap")), std::runtime_error);
  mcap::Writer writer(dir.path("x.mcap"));
  EXPECT_THROW(writer.add_channel(7, "topic", "cdr"), std::invalid_argument);  // no schema 7
  const std::vector<std::uint8_t> data = {1, 2, 3};
  EXPECT_THROW(writer.write(0, 1, 1, 1, data), std::invalid_argument);  // no channel yet
}

}  // namespace
}  // namespace ilm
