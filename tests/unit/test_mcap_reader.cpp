// ilm_mcap's reader on files of our own writer and of an outside one: the MCAP project's own
// McapWriter (@mcap/core under Node.js, tools/mcap-check/write_mcap.mjs) with zstd, lz4 and no
// chunk compression, and without chunks; on files cut short as a crash leaves them; and on
// corrupted files, whose errors must name the file and the offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "ilm/mcap/mcap_reader.hpp"
#include "ilm/mcap/mcap_writer.hpp"
#include "temp_dir.hpp"

namespace ilm {
namespace {

struct Written {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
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

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

/// Messages on channels 0..2 whose data starts with a unique marker ("#<index>#"), so a test can
/// find each one's bytes in the file; log times mostly rising, every 7th one back in time (a
/// recorder's queues deliver topics a little out of order).
std::vector<Written> random_messages(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 200), which(0, 2);
  std::vector<Written> out;
  std::uint32_t sequence[3] = {0, 0, 0};
  std::uint64_t t = 1'766'620'800'000'000'000ULL;
  for (int i = 0; i < n; ++i) {
    const int c = which(rng);
    t += 1'000'000ULL + static_cast<std::uint64_t>(byte(rng));
    const std::uint64_t log_time = i % 7 == 6 ? t - 5'000'000ULL : t;
    Written w{static_cast<std::uint16_t>(c), ++sequence[c], log_time, log_time - 300, {}};
    const std::string marker = "#" + std::to_string(i) + "#";
    w.data.assign(marker.begin(), marker.end());
    for (int k = length(rng); k > 0; --k) w.data.push_back(static_cast<std::uint8_t>(byte(rng)));
    out.push_back(std::move(w));
  }
  return out;
}

/// The messages in log-time order, file order among equal times: what the reader promises.
std::vector<Written> in_log_time_order(std::vector<Written> messages) {
  std::stable_sort(messages.begin(), messages.end(),
                   [](const Written& a, const Written& b) { return a.log_time < b.log_time; });
  return messages;
}

void expect_same(const mcap::Reader& reader, const std::vector<Written>& expected, const std::string& how) {
  const auto& seen = reader.messages();
  ASSERT_EQ(seen.size(), expected.size()) << how;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const mcap::MessageView& m = seen[i];
    const Written& w = expected[i];
    ASSERT_EQ(m.channel_id, w.channel) << how << " message " << i;
    ASSERT_EQ(m.sequence, w.sequence) << how << " message " << i;
    ASSERT_EQ(m.log_time, w.log_time) << how << " message " << i;
    ASSERT_EQ(m.publish_time, w.publish_time) << how << " message " << i;
    ASSERT_EQ(std::vector<std::uint8_t>(m.data, m.data + m.size), w.data) << how << " message " << i;
  }
}

const char* const kTopics[] = {"fused_state", "/ilm/pose", "health"};

void write_ours(const std::string& file, const std::vector<Written>& messages, std::size_t chunk_size) {
  mcap::WriterOptions options;
  options.chunk_size = chunk_size;
  mcap::Writer writer(file, options);
  const std::uint16_t idl =
      writer.add_schema("ilm::msg::FusedState", "omgidl", "struct FusedState { double x; };");
  const std::uint16_t ros =
      writer.add_schema("geometry_msgs/msg/PoseWithCovarianceStamped", "ros2msg", "std_msgs/Header header\n");
  writer.add_channel(idl, kTopics[0], "cdr", {{"dds_topic", "fused_state"}});
  writer.add_channel(ros, kTopics[1], "cdr");
  writer.add_channel(idl, kTopics[2], "cdr", {{"a", "1"}, {"b", "two"}});
  for (const Written& w : messages) writer.write(w.channel, w.sequence, w.log_time, w.publish_time, w.data);
  writer.close();
}

/// Writes `messages` with @mcap/core's McapWriter; `compression` "zstd", "lz4", "" or "unchunked".
void write_outside(const std::string& file, const std::string& spec_file,
                   const std::vector<Written>& messages, const std::string& compression) {
  nlohmann::json spec = {
      {"compression", compression == "unchunked" ? "" : compression},
      {"useChunks", compression != "unchunked"},
      {"chunkSize", 4096},
      {"profile", "ros2"},
      {"schemas",
       {{{"name", "ilm::msg::FusedState"}, {"encoding", "omgidl"}, {"data", "struct F { double x; };"}}}},
      {"channels", nlohmann::json::array()},
      {"messages", nlohmann::json::array()}};
  for (int c = 0; c < 3; ++c)
    spec["channels"].push_back({{"schema", c == 1 ? -1 : 0},
                                {"topic", kTopics[c]},
                                {"messageEncoding", "cdr"},
                                {"metadata", {{"n", std::to_string(c)}}}});
  for (const Written& w : messages)
    spec["messages"].push_back({{"channel", w.channel},
                                {"sequence", w.sequence},
                                {"logTime", std::to_string(w.log_time)},
                                {"publishTime", std::to_string(w.publish_time)},
                                {"data", hex(w.data)}});
  std::ofstream(spec_file) << spec.dump();
  const std::string command = "node " + std::string(ILM_SOURCE_DIR) + "/tools/mcap-check/write_mcap.mjs '" +
                              spec_file + "' '" + file + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
  ASSERT_EQ(pclose(pipe), 0) << "write_mcap.mjs failed: " << output;
}

TEST(McapReader, ReadsOurWritersFileThroughTheIndexInLogTimeOrder) {
  const TempDir dir;
  const std::string file = dir.path("ours.mcap");
  const std::vector<Written> written = random_messages(2000, 1);
  write_ours(file, written, 4096);
  const mcap::Reader reader(file);
  EXPECT_TRUE(reader.indexed());
  EXPECT_FALSE(reader.truncation());
  EXPECT_GT(reader.chunk_count(), 30u);
  EXPECT_EQ(reader.library(), "ilm");
  expect_same(reader, in_log_time_order(written), "ours");
  ASSERT_TRUE(reader.statistics());
  EXPECT_EQ(reader.statistics()->message_count, 2000u);
  EXPECT_EQ(reader.statistics()->chunk_count, reader.chunk_count());
  ASSERT_EQ(reader.channels().size(), 3u);
  const mcap::Channel& pose = reader.channels().at(1);
  EXPECT_EQ(pose.topic, "/ilm/pose");
  ASSERT_NE(reader.schema_of(pose), nullptr);
  EXPECT_EQ(reader.schema_of(pose)->encoding, "ros2msg");
  EXPECT_EQ(reader.schema_of(pose)->data, "std_msgs/Header header\n");
  EXPECT_EQ(reader.channels().at(2).metadata.at("b"), "two");
}

class OutsideWriter : public ::testing::TestWithParam<const char*> {};

TEST_P(OutsideWriter, EveryMessageOfTheMcapProjectsWriterIsReadInLogTimeOrder) {
  const std::string compression = GetParam();
  const TempDir dir;
  const std::string file = dir.path("outside.mcap");
  const std::vector<Written> written = random_messages(1500, 2);
  write_outside(file, dir.path("spec.json"), written, compression);
  const mcap::Reader reader(file);
  EXPECT_EQ(reader.profile(), "ros2");
  EXPECT_NE(reader.library().find("@mcap/core"), std::string::npos);
  EXPECT_FALSE(reader.truncation());
  // Chunked files come with chunk indexes; messages outside chunks are found by the linear scan.
  EXPECT_EQ(reader.indexed(), compression != "unchunked");
  if (compression != "unchunked") {
    EXPECT_GT(reader.chunk_count(), 10u);
  }
  expect_same(reader, in_log_time_order(written), compression);
  ASSERT_EQ(reader.channels().size(), 3u);
  EXPECT_EQ(reader.channels().at(1).schema_id, 0);  // a channel without a schema
  EXPECT_EQ(reader.channels().at(2).metadata.at("n"), "2");
  EXPECT_EQ(reader.schema_of(reader.channels().at(0))->data, "struct F { double x; };");
}

INSTANTIATE_TEST_SUITE_P(Compressions, OutsideWriter, ::testing::Values("zstd", "lz4", "", "unchunked"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           const std::string name = param.param;
                           return name.empty() ? std::string("none") : name;
                         });

TEST(McapReader, AFileCutShortGivesEveryCompleteMessageBeforeTheCut) {
  // What a recorder killed mid-run leaves: any prefix of the file. Each message's bytes are found in
  // the file by their marker; every message whose record ends before the cut must be read, also
  // those of the chunk being written, and nothing else.
  const TempDir dir;
  const std::string whole = dir.path("whole.mcap"), cut_file = dir.path("cut.mcap");
  const std::vector<Written> written = random_messages(600, 3);
  write_ours(whole, written, 8192);
  const std::vector<std::uint8_t> bytes = read_bytes(whole);
  std::vector<std::size_t> ends;  // where each message's data ends in the file (uncompressed chunks)
  for (const Written& w : written) {
    const auto at = std::search(bytes.begin(), bytes.end(), w.data.begin(), w.data.end());
    ASSERT_NE(at, bytes.end());
    ends.push_back(static_cast<std::size_t>(at - bytes.begin()) + w.data.size());
  }
  std::mt19937 rng(4);
  std::vector<std::size_t> cuts = {bytes.size() - 1, bytes.size() - 40, 9, 30};
  for (int i = 0; i < 40; ++i)
    cuts.push_back(std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng));
  for (const std::size_t cut : cuts) {
    write_bytes(cut_file, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    if (cut < 8) {
      EXPECT_THROW(mcap::Reader{cut_file}, mcap::FormatError) << "cut at " << cut;
      continue;
    }
    std::vector<Written> expected;
    for (std::size_t i = 0; i < written.size(); ++i)
      if (ends[i] <= cut) expected.push_back(written[i]);
    const mcap::Reader reader(cut_file);
    ASSERT_TRUE(reader.truncation()) << "cut at " << cut;
    EXPECT_NE(reader.truncation()->find(cut_file + ": offset "), std::string::npos) << *reader.truncation();
    EXPECT_FALSE(reader.indexed());
    expect_same(reader, in_log_time_order(expected), "cut at " + std::to_string(cut));
    // Asked to be strict, the same file is an error.
    EXPECT_THROW((mcap::Reader{cut_file, mcap::ReaderOptions{false}}), mcap::FormatError);
  }
}

/// The FormatError a file raises; fails the test when it raises none.
std::string error_of(const std::string& file) {
  try {
    const mcap::Reader reader(file);
  } catch (const mcap::FormatError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " was read without an error";
  return {};
}

TEST(McapReader, CorruptFilesAreRefusedNamingTheFileAndTheOffset) {
  const TempDir dir;
  const std::string whole = dir.path("whole.mcap"), bad = dir.path("bad.mcap");
  const std::vector<Written> written = random_messages(300, 5);
  write_ours(whole, written, 4096);
  const std::vector<std::uint8_t> bytes = read_bytes(whole);

  std::vector<std::uint8_t> b = bytes;
  b[1] = 'X';
  write_bytes(bad, b);
  EXPECT_EQ(error_of(bad), bad + ": offset 0: not an MCAP file (bad magic)");

  // One flipped bit in a message's bytes: its chunk's CRC.
  b = bytes;
  const auto message = std::search(b.begin(), b.end(), written[100].data.begin(), written[100].data.end());
  message[1] ^= 0x10;
  write_bytes(bad, b);
  std::string error = error_of(bad);
  EXPECT_NE(error.find(bad + ": offset "), std::string::npos) << error;
  EXPECT_NE(error.find("chunk CRC mismatch"), std::string::npos) << error;
  const std::uint64_t chunk_at = std::stoull(error.substr(bad.size() + 9));
  EXPECT_LT(chunk_at, static_cast<std::uint64_t>(message - b.begin()));  // the chunk holding it
  EXPECT_EQ(b[chunk_at], 0x06);                                          // a Chunk record starts there

  // A flipped bit in the data section outside any chunk (the first Channel's topic): the Data End's CRC.
  b = bytes;
  const std::string topic = "fused_state";
  const auto channel = std::search(b.begin(), b.end(), topic.begin(), topic.end());
  channel[0] ^= 0x01;
  write_bytes(bad, b);
  error = error_of(bad);
  EXPECT_NE(error.find("data section CRC mismatch"), std::string::npos) << error;

  // The same flip in the summary's copy (the last one in the file): the Footer's CRC.
  b = bytes;
  const auto last = std::find_end(b.begin(), b.end(), topic.begin(), topic.end());
  last[0] ^= 0x01;
  write_bytes(bad, b);
  error = error_of(bad);
  EXPECT_NE(error.find("summary CRC mismatch"), std::string::npos) << error;

  // Statistics that count more messages than the chunks hold: a linear scan looks for messages
  // outside the chunks (a writer may mix both), finds none, and says so. (CRCs zeroed: not computed.)
  b = bytes;
  const std::size_t footer = b.size() - 8 - 29;
  std::uint64_t summary_start = 0;
  for (int i = 7; i >= 0; --i)
    summary_start = (summary_start << 8) | b[footer + 9 + static_cast<std::size_t>(i)];
  std::fill_n(b.begin() + static_cast<long>(footer + 25), 4, 0);  // the Footer's CRC
  std::size_t pos = summary_start;
  while (b[pos] != 0x0B) {
    std::uint64_t length = 0;
    for (int i = 7; i >= 0; --i) length = (length << 8) | b[pos + 1 + static_cast<std::size_t>(i)];
    pos += 9 + length;
  }
  b[pos + 9] ^= 0x01;  // message_count 300 -> 301
  write_bytes(bad, b);
  error = error_of(bad);
  EXPECT_EQ(error, bad + ": offset " + std::to_string(summary_start) +
                       ": the Statistics count 301 messages, the file holds 300");

  // A chunk whose length runs past the end of the file, found through the index.
  b = bytes;
  b[chunk_at + 8] = 0x7f;  // the length's most significant byte
  write_bytes(bad, b);
  error = error_of(bad);
  EXPECT_EQ(error, bad + ": offset " + std::to_string(chunk_at) +
                       ": the Chunk record runs past the end of the file");
}

TEST(McapReader, ACorruptCompressedChunkIsRefused) {
  const TempDir dir;
  for (const char* compression : {"zstd", "lz4"}) {
    const std::string file = dir.path(std::string(compression) + ".mcap");
    write_outside(file, dir.path("spec.json"), random_messages(400, 6), compression);
    std::vector<std::uint8_t> b = read_bytes(file);
    // A byte in the middle of the first chunk's compressed records.
    const std::string name = compression;
    const auto at = std::search(b.begin(), b.end(), name.begin(), name.end());
    ASSERT_NE(at, b.end());
    at[static_cast<long>(name.size()) + 8 + 200] ^= 0x55;
    write_bytes(file, b);
    const std::string error = error_of(file);
    EXPECT_NE(error.find(file + ": offset "), std::string::npos) << error;
    EXPECT_TRUE(error.find("does not decompress") != std::string::npos ||
                error.find("decompresses to") != std::string::npos ||
                error.find("chunk CRC mismatch") != std::string::npos)
        << error;
  }
}

TEST(McapReader, AFileThatCannotBeOpenedIsNamed) {
  try {
    const mcap::Reader reader("/nonexistent/run.mcap");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/run.mcap: cannot open for reading");
  }
}

}  // namespace
}  // namespace ilm
