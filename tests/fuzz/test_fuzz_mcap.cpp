// The MCAP reader (ilm::mcap::Reader, what ilm-localize --mcap and ilm-perception --replay go
// through) on damaged files: our writer's files and @mcap/core's with zstd and lz4 chunks, with
// bytes flipped, inserted, deleted and repeated, the file cut anywhere, and length and offset fields
// overwritten with the values that break bounds checks (0, 1, the file's size, 2^32, 2^63,
// 2^64 - 1). Half the rounds start from a copy whose CRCs are zeroed (a writer may leave them out),
// so that the damage reaches the record parsing behind the CRC checks. A file either reads, with
// messages in log-time order that lie inside the reader's buffers, or is refused with a FormatError
// that names the file; never another exception, a crash, a hang or a sanitizer report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuzz_budget.hpp"
#include "ilm/mcap/mcap_reader.hpp"
#include "ilm/mcap/mcap_writer.hpp"
#include "mutate.hpp"

namespace ilm {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ilm_fuzz_mcap_" + std::to_string(getpid()) + "_" + name))
      .string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(text.data(), static_cast<std::streamsize>(text.size()));
}

std::uint64_t le(const std::string& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

/// The same file with every CRC zeroed (chunks, Data End, Footer): "not computed", which the
/// specification allows.
std::string without_crcs(std::string b) {
  for (std::size_t pos = 8; pos + 9 <= b.size();) {
    const auto opcode = static_cast<unsigned char>(b[pos]);
    const std::uint64_t length = le(b, pos + 1, 8);
    if (length > b.size() - pos - 9) break;
    const std::size_t content = pos + 9;
    if (opcode == 0x06 && length >= 28) std::fill_n(b.begin() + static_cast<long>(content + 24), 4, '\0');
    if (opcode == 0x0F && length >= 4) std::fill_n(b.begin() + static_cast<long>(content), 4, '\0');
    if (opcode == 0x02 && length >= 20) std::fill_n(b.begin() + static_cast<long>(content + 16), 4, '\0');
    pos = content + length;
  }
  return b;
}

std::string ours() {
  const std::string path = temp_path("ours.mcap");
  {
    mcap::WriterOptions options;
    options.chunk_size = 1024;
    mcap::Writer writer(path, options);
    const auto schema = writer.add_schema("ilm::msg::Odometry", "omgidl", "struct Odometry { double v; };");
    const auto a = writer.add_channel(schema, "odometry", "cdr", {{"k", "v"}});
    const auto b = writer.add_channel(schema, "fused_state", "cdr");
    for (std::uint32_t i = 1; i <= 120; ++i)
      writer.write(i % 3 ? a : b, i, 1'000'000ULL * i + (i % 5) * 700'000ULL, 1000ULL * i,
                   std::vector<std::uint8_t>(8 + i % 40, static_cast<std::uint8_t>(i)));
    writer.close();
  }
  std::string text = read_text(path);
  std::remove(path.c_str());
  return text;
}

/// A file of @mcap/core's McapWriter with `compression` chunks (tools/mcap-check/write_mcap.mjs).
std::string outside(const std::string& compression) {
  nlohmann::json spec = {{"compression", compression},
                         {"chunkSize", 512},
                         {"schemas", {{{"name", "s"}, {"encoding", "ros2msg"}, {"data", "float64 x\n"}}}},
                         {"channels", {{{"schema", 0}, {"topic", "/odometry"}, {"messageEncoding", "cdr"}}}},
                         {"messages", nlohmann::json::array()}};
  for (int i = 1; i <= 80; ++i)
    spec["messages"].push_back({{"channel", 0},
                                {"sequence", i},
                                {"logTime", std::to_string(1000 * i)},
                                {"publishTime", std::to_string(1000 * i)},
                                {"data", std::string(2 * (4 + i % 30), "0123456789abcdef"[i % 16])}});
  const std::string spec_path = temp_path(compression + ".json"), path = temp_path(compression + ".mcap");
  write_text(spec_path, spec.dump());
  const std::string command = "node " + std::string(ILM_SOURCE_DIR) + "/tools/mcap-check/write_mcap.mjs " +
                              spec_path + " " + path + " > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::string text = read_text(path);
  std::remove(spec_path.c_str());
  std::remove(path.c_str());
  return text;
}

/// Overwrites 2, 4 or 8 bytes at a random place with a value that breaks a bounds check.
void overwrite_field(std::mt19937& rng, std::string& b) {
  if (b.size() < 8) return;
  const int width = fuzz::pick_from(rng, std::vector<int>{2, 4, 8});
  const std::vector<std::uint64_t> values = {
      0, 1, b.size(), b.size() - 1, b.size() + 1, 1ULL << 32, (1ULL << 32) - 1, 1ULL << 63, ~0ULL, ~0ULL - 8};
  const std::uint64_t v = fuzz::pick_from(rng, values);
  const std::size_t at = fuzz::pick(rng, b.size() - static_cast<std::size_t>(width) + 1);
  for (int i = 0; i < width; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i));
}

TEST(FuzzMcap, DamagedFilesReadOrAreRefusedWithAFormatError) {
  const std::vector<std::string> seeds = {ours(), outside("zstd"), outside("lz4")};
  std::vector<std::string> crcless;
  for (const std::string& s : seeds) crcless.push_back(without_crcs(s));
  for (const std::string& s : crcless)
    ASSERT_NO_THROW(mcap::Reader{[&] {
      const std::string p = temp_path("check.mcap");
      write_text(p, s);
      return p;
    }()})
        << "a seed without CRCs must read";
  fuzz::Budget budget("mcap.reader", 3000, 5.0);
  std::mt19937& rng = budget.rng();
  const std::string path = temp_path("fuzzed.mcap");
  unsigned long long read = 0, refused = 0, truncated = 0, messages = 0, last_bytes = 0;
  while (budget.next()) {
    std::string b = fuzz::pick_from(rng, fuzz::chance(rng, 0.5) ? crcless : seeds);
    for (std::size_t k = 0, n = 1 + fuzz::pick(rng, 3); k < n; ++k) {
      if (fuzz::chance(rng, 0.4))
        overwrite_field(rng, b);
      else
        fuzz::mutate_bytes(rng, b);
    }
    write_text(path, b);
    try {
      const mcap::Reader reader(path);
      ++read;
      truncated += reader.truncation().has_value();
      std::uint64_t last = 0;
      for (const mcap::MessageView& m : reader.messages()) {
        ASSERT_GE(m.log_time, last) << "messages out of log-time order (seed " << budget.seed() << ")";
        last = m.log_time;
        ASSERT_LE(m.size, b.size() + (1u << 30)) << "a message larger than any buffer";
        ASSERT_TRUE(reader.channels().count(m.channel_id)) << "a message of no channel";
        if (m.size > 0) last_bytes += m.data[m.size - 1];  // inside its buffer (under ASan)
        ++messages;
      }
    } catch (const mcap::FormatError& e) {
      ++refused;
      ASSERT_EQ(std::string(e.what()).rfind(path + ": offset ", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "not a FormatError: " << e.what() << " (seed " << budget.seed() << ", iteration "
             << budget.done() << ")";
    }
  }
  std::remove(path.c_str());
  budget.report(std::to_string(read) + " read (" + std::to_string(truncated) + " cut short, " +
                std::to_string(messages) + " messages, last bytes sum " + std::to_string(last_bytes) + "), " +
                std::to_string(refused) + " refused");
  EXPECT_GT(read, 0u);
  EXPECT_GT(refused, 0u);
}

}  // namespace
}  // namespace ilm
