#pragma once
// Reads an MCAP file (MCAP format specification, major version 0: https://mcap.dev/spec) written by
// our Writer or by any other writer (the MCAP project's own libraries, rosbag2): the header, every
// Schema and Channel, and every Message in log-time order, across Chunk records compressed with
// "zstd", "lz4" (an LZ4 frame) or not at all.
//
// Two ways through a file:
//   - indexed: a file that ends in a Footer whose summary holds Chunk Index records is read chunk by
//     chunk at the offsets the index gives (each chunk's Message Index records are checked against
//     the messages found in it), plus the Statistics;
//   - linear: a file without a summary, or one cut short (a recorder killed mid-run leaves no footer),
//     is read record by record from the start. Every complete message before the cut is kept: also
//     those of an uncompressed chunk that was being written when the file ended. The cut is not an
//     error by default: truncation() says where it was.
// Every CRC the file fills in (not zero) is checked: each chunk's over its uncompressed records, the
// Data End's over the data section, the Footer's over the summary. A malformed file (bad magic, a
// record longer than the file, a CRC mismatch, an unknown compression, a message of an unknown
// channel) throws FormatError, whose message names the file and the byte offset of the record.
//
// The whole file is read into memory (a game's recording is tens of MB); messages point into it, or
// into their chunk's decompressed records, as long as the Reader lives.

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ilm::mcap {

/// A malformed file: what() is "<file>: offset <N>: <reason>".
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& path, std::uint64_t offset, const std::string& reason);
  std::uint64_t offset() const { return offset_; }

 private:
  std::uint64_t offset_;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;      ///< e.g. "ilm::msg::FusedState", "nav_msgs/msg/Odometry"
  std::string encoding;  ///< "omgidl", "ros2msg", ...
  std::string data;      ///< the schema text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic;
  std::string message_encoding;  ///< "cdr", ...
  std::map<std::string, std::string> metadata;
};

/// One message; `data` points into the Reader's buffers.
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< [ns] when it was recorded
  std::uint64_t publish_time = 0;  ///< [ns] when it was sent
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ReaderOptions {
  /// false: a file cut short throws FormatError instead of giving the messages before the cut.
  bool allow_truncated = true;
};

class Reader {
 public:
  /// Reads and checks the whole file; throws FormatError for a malformed one and
  /// std::runtime_error naming the file when it cannot be opened.
  explicit Reader(const std::string& path, ReaderOptions options = {});
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::string& profile() const { return profile_; }  ///< Header.profile: "ros2", "" ...
  const std::string& library() const { return library_; }  ///< Header.library: who wrote it
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  /// The schema of a channel, nullptr when it has none.
  const Schema* schema_of(const Channel& channel) const;
  /// Every message, in log-time order (file order among equal times).
  const std::vector<MessageView>& messages() const { return messages_; }
  /// The summary's statistics, when the file has them.
  const std::optional<Statistics>& statistics() const { return statistics_; }

  /// True when the summary's chunk indexes located the chunks; false for a linear scan.
  bool indexed() const { return indexed_; }
  std::size_t chunk_count() const { return chunks_read_; }
  /// Where and why a file cut short ended ("<file>: offset N: ..."); nullopt for a whole file.
  const std::optional<std::string>& truncation() const { return truncation_; }

 private:
  struct Span;
  void read_file();
  bool read_summary();  // false: no usable summary (a linear scan follows)
  void read_indexed();
  void scan_linear();
  /// `whole`: false for a chunk cut short by the end of the file (its complete records are read).
  void read_chunk(std::uint64_t offset, const Span& content, bool whole);
  void read_records_of_chunk(std::uint64_t chunk_offset, const std::uint8_t* records, std::size_t size,
                             bool cut_short);
  void add_schema(std::uint64_t offset, const Span& content);
  void add_channel(std::uint64_t offset, const Span& content);
  void add_message(std::uint64_t offset, const std::uint8_t* content, std::size_t size);
  void check_messages_have_channels() const;
  [[noreturn]] void fail(std::uint64_t offset, const std::string& reason) const;
  void cut(std::uint64_t offset, const std::string& reason);

  std::string path_;
  ReaderOptions options_;
  std::vector<std::uint8_t> file_;
  std::vector<std::vector<std::uint8_t>> decompressed_;  // the compressed chunks' records
  std::string profile_, library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_offsets_;  // where each was first defined
  std::vector<MessageView> messages_;
  std::vector<std::uint64_t> message_offsets_;  // where each message was found, for the errors
  std::optional<Statistics> statistics_;
  std::uint64_t header_end_ = 0;
  std::uint64_t summary_start_ = 0;
  std::vector<std::uint64_t> chunk_offsets_;  // from the summary's chunk indexes
  std::vector<std::map<std::uint16_t, std::uint64_t>> chunk_message_index_offsets_;
  bool closed_ = false;  // the file ends in a Footer and the magic
  bool indexed_ = false;
  std::size_t chunks_read_ = 0;
  std::optional<std::string> truncation_;
};

}  // namespace ilm::mcap
