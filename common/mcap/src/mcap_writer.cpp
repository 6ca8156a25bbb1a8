#include "ilm/mcap/mcap_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>

#include "mcap_format.hpp"

namespace ilm::mcap {
namespace {

using namespace format;  // the opcodes and the magic (mcap_format.hpp)

/// Little-endian serialization of the specification's field types.
class Bytes {
 public:
  Bytes& u8(std::uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  Bytes& u16(std::uint16_t v) { return le(v, 2); }
  Bytes& u32(std::uint32_t v) { return le(v, 4); }
  Bytes& u64(std::uint64_t v) { return le(v, 8); }
  /// String: uint32 length, then UTF-8 bytes.
  Bytes& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
    return *this;
  }
  /// Bytes with a uint32 length (Schema.data).
  Bytes& bytes32(const std::string& s) { return str(s); }
  Bytes& raw(const std::uint8_t* data, std::size_t size) {
    b_.insert(b_.end(), data, data + size);
    return *this;
  }
  Bytes& raw(const std::vector<std::uint8_t>& v) { return raw(v.data(), v.size()); }
  /// Map<string, string>, Map<uint16, uint64>, Array<...>: uint32 byte length, then the entries.
  Bytes& prefixed32(const Bytes& entries) {
    u32(static_cast<std::uint32_t>(entries.b_.size()));
    return raw(entries.b_);
  }
  const std::vector<std::uint8_t>& get() const { return b_; }

 private:
  Bytes& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  std::vector<std::uint8_t> b_;
};

/// <opcode><uint64 content length><content>
std::vector<std::uint8_t> record(Opcode opcode, const Bytes& content) {
  Bytes r;
  r.u8(opcode).u64(content.get().size()).raw(content.get());
  return r.get();
}

unsigned long crc(unsigned long running, const std::vector<std::uint8_t>& bytes) {
  return crc32(running, bytes.data(), static_cast<uInt>(bytes.size()));
}

}  // namespace

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  open_ = true;
  data_crc_ = crc32(0L, Z_NULL, 0);
  put(std::vector<std::uint8_t>(std::begin(kMagic), std::end(kMagic)));
  put(record(kHeader, Bytes().str(options_.profile).str(options_.library)));
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {  // a destructor cannot report: close() does
  }
}

void Writer::put(const std::vector<std::uint8_t>& bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  data_crc_ = crc(data_crc_, bytes);
  offset_ += bytes.size();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back(record(kSchema, Bytes().u16(id).str(name).str(encoding).bytes32(data)));
  put(schemas_.back());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size())
    throw std::invalid_argument("mcap: unknown schema id " + std::to_string(schema_id));
  const auto id = static_cast<std::uint16_t>(channels_.size());
  Bytes entries;
  for (const auto& [key, value] : metadata) entries.str(key).str(value);
  channels_.push_back(
      record(kChannel, Bytes().u16(id).u16(schema_id).str(topic).str(message_encoding).prefixed32(entries)));
  put(channels_.back());
  channel_counts_[id] = 0;
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (!open_) throw std::logic_error("mcap: write after close");
  if (channel_id >= channels_.size())
    throw std::invalid_argument("mcap: unknown channel id " + std::to_string(channel_id));
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  const std::vector<std::uint8_t> message =
      record(kMessage, Bytes().u16(channel_id).u32(sequence).u64(log_time).u64(publish_time).raw(data, size));
  chunk_.insert(chunk_.end(), message.begin(), message.end());
  first_time_ = message_count_ == 0 ? log_time : std::min(first_time_, log_time);
  last_time_ = message_count_ == 0 ? log_time : std::max(last_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  const std::uint64_t chunk_offset = offset_;
  const unsigned long records_crc = crc(crc32(0L, Z_NULL, 0), chunk_);
  const std::vector<std::uint8_t> chunk = record(kChunk, Bytes()
                                                             .u64(chunk_start_)
                                                             .u64(chunk_end_)
                                                             .u64(chunk_.size())
                                                             .u32(static_cast<std::uint32_t>(records_crc))
                                                             .str("")  // no compression
                                                             .u64(chunk_.size())
                                                             .raw(chunk_));
  put(chunk);
  // A Message Index per channel of the chunk: (log time, offset in the chunk's records).
  const std::uint64_t indexes_offset = offset_;
  Bytes index_offsets;
  for (const auto& [channel, entries] : chunk_index_) {
    index_offsets.u16(channel).u64(offset_);
    Bytes tuples;
    for (const auto& [time, offset] : entries) tuples.u64(time).u64(offset);
    put(record(kMessageIndex, Bytes().u16(channel).prefixed32(tuples)));
  }
  chunk_indexes_.push_back(record(kChunkIndex, Bytes()
                                                   .u64(chunk_start_)
                                                   .u64(chunk_end_)
                                                   .u64(chunk_offset)
                                                   .u64(chunk.size())
                                                   .prefixed32(index_offsets)
                                                   .u64(offset_ - indexes_offset)
                                                   .str("")
                                                   .u64(chunk_.size())
                                                   .u64(chunk_.size())));
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::close() {
  if (!open_) return;
  open_ = false;
  flush_chunk();
  put(record(kDataEnd, Bytes().u32(static_cast<std::uint32_t>(data_crc_))));

  // Summary section: each group's records, and where the group starts (for Summary Offset).
  const std::uint64_t summary_start = offset_;
  unsigned long summary_crc = crc32(0L, Z_NULL, 0);
  const auto summary_put = [&](const std::vector<std::uint8_t>& bytes) {
    put(bytes);
    summary_crc = crc(summary_crc, bytes);
  };
  std::vector<std::vector<std::uint8_t>> offsets;
  const auto group = [&](Opcode opcode, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : records) summary_put(r);
    offsets.push_back(record(kSummaryOffset, Bytes().u8(opcode).u64(start).u64(offset_ - start)));
  };
  group(kSchema, schemas_);
  group(kChannel, channels_);
  Bytes counts;
  for (const auto& [channel, count] : channel_counts_) counts.u16(channel).u64(count);
  group(kStatistics, {record(kStatistics, Bytes()
                                              .u64(message_count_)
                                              .u16(static_cast<std::uint16_t>(schemas_.size()))
                                              .u32(static_cast<std::uint32_t>(channels_.size()))
                                              .u32(0)  // attachments
                                              .u32(0)  // metadata
                                              .u32(static_cast<std::uint32_t>(chunk_indexes_.size()))
                                              .u64(first_time_)
                                              .u64(last_time_)
                                              .prefixed32(counts))});
  group(kChunkIndex, chunk_indexes_);
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& r : offsets) summary_put(r);

  // Footer: its CRC covers the summary and summary offset sections and the footer up to the CRC.
  Bytes footer_head;
  footer_head.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  summary_put(footer_head.get());
  put(Bytes().u32(static_cast<std::uint32_t>(summary_crc)).get());
  put(std::vector<std::uint8_t>(std::begin(kMagic), std::end(kMagic)));
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": could not be written whole (disk full?)");
}

}  // namespace ilm::mcap
