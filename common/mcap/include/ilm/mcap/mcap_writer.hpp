#pragma once
// Writes an MCAP file (MCAP format specification, major version 0: https://mcap.dev/spec):
//   <Magic><Header><Data section><Summary section><Summary Offset section><Footer><Magic>
// Schemas and channels are written in the data section before their first message; messages go
// into uncompressed Chunk records, each followed by its Message Index records, so that a reader
// can seek by time. The summary repeats every Schema and Channel and holds the Statistics and a
// Chunk Index per chunk; Summary Offset records point at each group. Every CRC the format has is
// filled (chunk, data section, summary). Records are little-endian; strings and byte arrays are
// length-prefixed (uint32), as are maps and arrays (their byte length).
//
// Not thread-safe: one writer per file, fed from one thread (the monitor's recorder queues).

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace ilm::mcap {

struct WriterOptions {
  std::string profile;               ///< Header.profile: "" for our own, "ros2" for a ROS 2 bag
  std::string library = "ilm";       ///< Header.library: who wrote it
  std::size_t chunk_size = 1 << 20;  ///< [bytes] a chunk is closed once its records exceed this
};

class Writer {
 public:
  /// Opens `path` for writing; throws std::runtime_error naming the file when it cannot.
  Writer(const std::string& path, WriterOptions options = {});
  /// Closes the file (close()) if it is still open; errors are swallowed here, call close() to see them.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// A schema: `encoding` "omgidl" (IDL text), "ros2msg" (a ROS 2 .msg definition with its
  /// dependencies), ...; returns its id (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel: `message_encoding` "cdr" for DDS and ROS 2 samples; returns its id (0, 1, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// One message. `log_time` and `publish_time` [ns since the epoch]: when it was received and sent.
  /// Throws std::invalid_argument for a channel that was never added.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, const std::vector<std::uint8_t>& data) {
    write(channel_id, sequence, log_time, publish_time, data.data(), data.size());
  }
  /// Writes the last chunk, the summary and the footer, and closes the file. Throws
  /// std::runtime_error when the file could not be written whole. A second call does nothing.
  void close();

  std::uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndex;
  void flush_chunk();
  void put(const std::vector<std::uint8_t>& bytes);  // to the file, counting the data section's CRC

  std::string path_;
  WriterOptions options_;
  std::ofstream out_;
  bool open_ = false;
  std::uint64_t offset_ = 0;                                   // bytes written so far
  unsigned long data_crc_ = 0;                                 // running CRC-32 of the data section
  std::vector<std::vector<std::uint8_t>> schemas_, channels_;  // their records, for the summary
  // The chunk being filled: its records, its time span, and each channel's (log time, offset).
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<std::vector<std::uint8_t>> chunk_indexes_;  // ChunkIndex records, for the summary
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

}  // namespace ilm::mcap
