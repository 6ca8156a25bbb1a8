#include "ilm/mcap/mcap_reader.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <numeric>
#include <set>

#include "mcap_format.hpp"

namespace ilm::mcap {
namespace {

using namespace format;  // the opcodes and the magic (mcap_format.hpp)
constexpr std::size_t kMagicSize = sizeof kMagic;
constexpr std::size_t kRecordHead = 1 + 8;             // opcode, content length
constexpr std::size_t kFooterSize = kRecordHead + 20;  // summary start, summary offset start, CRC
constexpr std::size_t kMessageHead = 2 + 4 + 8 + 8;    // channel, sequence, log time, publish time
// [bytes] the largest decompressed chunk taken: writers close chunks at a few MB (ours at 1 MiB,
// @mcap/core's and rosbag2's defaults a few MiB); a claim beyond is a damaged file, not a reason to
// allocate gigabytes.
constexpr std::uint64_t kMaxChunk = std::uint64_t{1} << 30;

std::uint64_t le(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::uint32_t crc_of(const std::uint8_t* data, std::size_t size) {
  unsigned long crc = crc32(0L, Z_NULL, 0);
  // zlib's length is a uInt: feed a large section in pieces.
  while (size > 0) {
    const std::size_t n = std::min<std::size_t>(size, 1u << 30);
    crc = crc32(crc, data, static_cast<uInt>(n));
    data += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string hex32(std::uint32_t v) {
  char text[11];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

/// The fields of one record's content, read in order; running past its end is an error that names
/// the record (the caller's `fail`).
class Fields {
 public:
  template <class Fail>
  Fields(const std::uint8_t* data, std::size_t size, const char* record, Fail fail)
      : p_(data), end_(data + size), record_(record), fail_(std::move(fail)) {}

  std::uint16_t u16() { return static_cast<std::uint16_t>(le(take(2), 2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(take(4), 4)); }
  std::uint64_t u64() { return le(take(8), 8); }
  std::string str() {
    const std::uint32_t n = u32();
    const std::uint8_t* s = take(n);
    return std::string(reinterpret_cast<const char*>(s), n);
  }
  /// A uint32-prefixed map, array or byte string: its bytes as a Fields of their own.
  Fields prefixed32() {
    const std::uint32_t n = u32();
    return Fields(take(n), n, record_, fail_);
  }
  /// A uint64-prefixed byte array (Chunk.records): where it starts and how long it says it is; the
  /// caller checks that it fits (a chunk cut short).
  const std::uint8_t* here() const { return p_; }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  bool done() const { return p_ == end_; }

 private:
  const std::uint8_t* take(std::uint64_t n) {
    if (n > left()) fail_(std::string(record_) + " record too short for its fields");
    const std::uint8_t* at = p_;
    p_ += n;
    return at;
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  const char* record_;
  std::function<void(const std::string&)> fail_;
};

}  // namespace

FormatError::FormatError(const std::string& path, std::uint64_t offset, const std::string& reason)
    : std::runtime_error(path + ": offset " + std::to_string(offset) + ": " + reason), offset_(offset) {}

struct Reader::Span {
  const std::uint8_t* data;
  std::size_t size;
};

Reader::Reader(const std::string& path, ReaderOptions options) : path_(path), options_(options) {
  read_file();
  if (file_.size() < kMagicSize || !std::equal(std::begin(kMagic), std::end(kMagic), file_.begin()))
    fail(0, "not an MCAP file (bad magic)");
  // The Header record follows the magic.
  if (file_.size() < kMagicSize + kRecordHead) {
    cut(kMagicSize, "the file ends before its Header record");
    return;
  }
  if (file_[kMagicSize] != kHeader) fail(kMagicSize, "the first record is not a Header");
  const std::uint64_t length = le(&file_[kMagicSize + 1], 8);
  if (length > file_.size() - kMagicSize - kRecordHead) {
    cut(kMagicSize, "the Header record runs past the end of the file");
    return;
  }
  Fields header(&file_[kMagicSize + kRecordHead], length, "Header",
                [this](const std::string& why) { fail(kMagicSize, why); });
  profile_ = header.str();
  library_ = header.str();
  header_end_ = kMagicSize + kRecordHead + length;

  if (read_summary()) {
    read_indexed();
    // Messages outside the chunks (a writer may mix both) have no index: the statistics count them,
    // and a linear scan finds them.
    if (statistics_ && statistics_->message_count != messages_.size()) {
      messages_.clear();
      message_offsets_.clear();
      decompressed_.clear();
      chunks_read_ = 0;
      indexed_ = false;
    }
  }
  if (!indexed_) {
    scan_linear();
    if (!closed_ && !truncation_) cut(file_.size(), "the file ends without its Footer and closing magic");
    if (statistics_ && !truncation_ && statistics_->message_count != messages_.size())
      fail(summary_start_, "the Statistics count " + std::to_string(statistics_->message_count) +
                               " messages, the file holds " + std::to_string(messages_.size()));
  }
  check_messages_have_channels();
  // Log-time order; file order among equal times (a stable sort).
  std::vector<std::size_t> order(messages_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [this](std::size_t a, std::size_t b) {
    return messages_[a].log_time < messages_[b].log_time;
  });
  std::vector<MessageView> sorted;
  sorted.reserve(order.size());
  for (const std::size_t i : order) sorted.push_back(messages_[i]);
  messages_ = std::move(sorted);
}

void Reader::read_file() {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw std::runtime_error(path_ + ": cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  file_.resize(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)));
  if (!file_.empty() && !in.read(reinterpret_cast<char*>(file_.data()), static_cast<std::streamsize>(size)))
    throw std::runtime_error(path_ + ": cannot read the file");
}

void Reader::fail(std::uint64_t offset, const std::string& reason) const {
  throw FormatError(path_, offset, reason);
}

void Reader::cut(std::uint64_t offset, const std::string& reason) {
  if (!options_.allow_truncated) fail(offset, reason + " (the file is cut short)");
  truncation_ = FormatError(path_, offset, reason).what();
}

const Schema* Reader::schema_of(const Channel& channel) const {
  const auto it = schemas_.find(channel.schema_id);
  return it == schemas_.end() ? nullptr : &it->second;
}

bool Reader::read_summary() {
  // <Footer><Magic> at the end; without them the file was cut short (or never closed).
  if (file_.size() < header_end_ + kFooterSize + kMagicSize) return false;
  const std::size_t magic_at = file_.size() - kMagicSize;
  if (!std::equal(std::begin(kMagic), std::end(kMagic),
                  file_.begin() + static_cast<std::ptrdiff_t>(magic_at)))
    return false;
  closed_ = true;
  const std::size_t footer_at = magic_at - kFooterSize;
  if (file_[footer_at] != kFooter || le(&file_[footer_at + 1], 8) != 20)
    fail(footer_at, "the record before the closing magic is not a Footer");
  const std::uint64_t summary_start = le(&file_[footer_at + 9], 8);
  const std::uint64_t summary_offset_start = le(&file_[footer_at + 17], 8);
  const auto summary_crc = static_cast<std::uint32_t>(le(&file_[footer_at + 25], 4));
  if (summary_start == 0) return false;  // no summary section
  if (summary_start < header_end_ || summary_start > footer_at ||
      (summary_offset_start != 0 &&
       (summary_offset_start < summary_start || summary_offset_start > footer_at)))
    fail(footer_at, "the Footer's summary offsets lie outside the file");
  if (summary_crc != 0) {
    // Over the summary and summary offset sections and the Footer up to its CRC field.
    const std::uint32_t crc = crc_of(&file_[summary_start], footer_at + 25 - summary_start);
    if (crc != summary_crc)
      fail(footer_at,
           "summary CRC mismatch: the Footer says " + hex32(summary_crc) + ", the summary has " + hex32(crc));
  }
  summary_start_ = summary_start;
  const std::uint64_t end = summary_offset_start != 0 ? summary_offset_start : footer_at;
  for (std::uint64_t pos = summary_start; pos < end;) {
    if (end - pos < kRecordHead) fail(pos, "a summary record's header runs past the summary section");
    const std::uint8_t opcode = file_[pos];
    const std::uint64_t length = le(&file_[pos + 1], 8);
    if (length > end - pos - kRecordHead) fail(pos, "a summary record runs past the summary section");
    const Span content{&file_[pos + kRecordHead], static_cast<std::size_t>(length)};
    const auto at_pos = [this, pos](const std::string& why) { fail(pos, why); };
    if (opcode == kSchema) {
      add_schema(pos, content);
    } else if (opcode == kChannel) {
      add_channel(pos, content);
    } else if (opcode == kStatistics) {
      Fields f(content.data, content.size, "Statistics", at_pos);
      Statistics s;
      s.message_count = f.u64();
      s.schema_count = f.u16();
      s.channel_count = f.u32();
      f.u32();  // attachments
      f.u32();  // metadata
      s.chunk_count = f.u32();
      s.message_start_time = f.u64();
      s.message_end_time = f.u64();
      for (Fields counts = f.prefixed32(); !counts.done();) {
        const std::uint16_t channel = counts.u16();
        s.channel_message_counts[channel] = counts.u64();
      }
      statistics_ = s;
    } else if (opcode == kChunkIndex) {
      Fields f(content.data, content.size, "Chunk Index", at_pos);
      f.u64();  // message start time
      f.u64();  // message end time
      const std::uint64_t chunk_offset = f.u64();
      const std::uint64_t chunk_length = f.u64();
      std::map<std::uint16_t, std::uint64_t> index_offsets;
      for (Fields offsets = f.prefixed32(); !offsets.done();) {
        const std::uint16_t channel = offsets.u16();
        index_offsets[channel] = offsets.u64();
      }
      if (chunk_offset < header_end_ || chunk_offset >= summary_start ||
          chunk_length > summary_start - chunk_offset)
        fail(pos, "a Chunk Index points at a chunk outside the data section");
      chunk_offsets_.push_back(chunk_offset);
      chunk_message_index_offsets_.push_back(std::move(index_offsets));
    }  // attachment and metadata indexes, summary offsets: nothing this reader needs
    pos += kRecordHead + length;
  }
  // Messages outside chunks have no index: such a file is read linearly.
  return !chunk_offsets_.empty();
}

void Reader::read_indexed() {
  indexed_ = true;
  for (std::size_t i = 0; i < chunk_offsets_.size(); ++i) {
    const std::uint64_t at = chunk_offsets_[i];
    if (file_[at] != kChunk) fail(at, "a Chunk Index points at a record that is not a Chunk");
    const std::uint64_t length = le(&file_[at + 1], 8);
    if (length > file_.size() - at - kRecordHead) fail(at, "the Chunk record runs past the end of the file");
    const std::size_t before = messages_.size();
    read_chunk(at, Span{&file_[at + kRecordHead], static_cast<std::size_t>(length)}, true);
    // Each Message Index record of the chunk must point at a message of its channel in it.
    std::set<std::pair<std::uint16_t, std::uint64_t>> found;  // (channel, log time)
    for (std::size_t m = before; m < messages_.size(); ++m)
      found.emplace(messages_[m].channel_id, messages_[m].log_time);
    for (const auto& [channel, index_at] : chunk_message_index_offsets_[i]) {
      if (index_at + kRecordHead > file_.size() || file_[index_at] != kMessageIndex)
        fail(index_at, "a Chunk Index points at a record that is not a Message Index");
      const std::uint64_t index_length = le(&file_[index_at + 1], 8);
      if (index_length > file_.size() - index_at - kRecordHead)
        fail(index_at, "the Message Index record runs past the end of the file");
      Fields f(&file_[index_at + kRecordHead], index_length, "Message Index",
               [this, index_at](const std::string& why) { fail(index_at, why); });
      if (f.u16() != channel) fail(index_at, "the Message Index is not of the channel its Chunk Index names");
      for (Fields entries = f.prefixed32(); !entries.done();) {
        const std::uint64_t time = entries.u64();
        entries.u64();  // offset in the chunk's records
        if (!found.count({channel, time}))
          fail(index_at, "the Message Index lists a message of channel " + std::to_string(channel) +
                             " at log time " + std::to_string(time) + " that its chunk does not hold");
      }
    }
  }
  // After the chunks, whose own CRCs say more precisely where a flipped bit is. The Data End record closes
  // the data section, right before the summary: its CRC covers the bytes from the opening magic on.
  const std::uint64_t data_end_at = summary_start_ - (kRecordHead + 4);
  if (summary_start_ >= header_end_ + kRecordHead + 4 && file_[data_end_at] == kDataEnd &&
      le(&file_[data_end_at + 1], 8) == 4) {
    const auto stored = static_cast<std::uint32_t>(le(&file_[data_end_at + kRecordHead], 4));
    if (stored != 0 && crc_of(file_.data(), data_end_at) != stored)
      fail(data_end_at, "data section CRC mismatch: the Data End says " + hex32(stored) + ", the data has " +
                            hex32(crc_of(file_.data(), data_end_at)));
  }
}

void Reader::scan_linear() {
  std::uint64_t pos = header_end_;
  while (true) {
    if (pos == file_.size()) {
      cut(pos, "the file ends without a Data End record (not closed)");
      return;
    }
    if (file_.size() - pos < kRecordHead) {
      cut(pos, "a record's header is cut short by the end of the file");
      return;
    }
    const std::uint8_t opcode = file_[pos];
    const std::uint64_t length = le(&file_[pos + 1], 8);
    const std::uint64_t left = file_.size() - pos - kRecordHead;
    const Span content{&file_[pos + kRecordHead], static_cast<std::size_t>(std::min(length, left))};
    if (length > left) {
      // A chunk being written when the recorder stopped: its complete messages are still there
      // when it is not compressed.
      std::string kept;
      if (opcode == kChunk) {
        const std::size_t before = messages_.size();
        try {
          read_chunk(pos, content, false);
        } catch (const FormatError&) {  // the cut fell inside the chunk's own fields: none to keep
        }
        kept = "; " + std::to_string(messages_.size() - before) + " complete messages of it kept";
      }
      cut(pos, "record (opcode " + std::to_string(opcode) + ") of " + std::to_string(length) +
                   " bytes cut short by the end of the file after " + std::to_string(left) + kept);
      return;
    }
    switch (opcode) {
      case kSchema:
        add_schema(pos, content);
        break;
      case kChannel:
        add_channel(pos, content);
        break;
      case kMessage:
        add_message(pos, content.data, content.size);
        break;
      case kChunk:
        read_chunk(pos, content, true);
        break;
      case kHeader:
        fail(pos, "a second Header record");
      case kDataEnd: {
        Fields f(content.data, content.size, "Data End",
                 [this, pos](const std::string& why) { fail(pos, why); });
        const std::uint32_t stored = f.u32();
        const std::uint32_t crc = crc_of(file_.data(), pos);
        if (stored != 0 && crc != stored)
          fail(pos, "data section CRC mismatch: the Data End says " + hex32(stored) + ", the data has " +
                        hex32(crc));
        return;  // the summary follows: read_summary() took what it needs
      }
      case kFooter:
        return;  // a file without a Data End record (allowed before the specification had one)
      default:
        break;  // message indexes, attachments, metadata: nothing this reader needs
    }
    pos += kRecordHead + length;
  }
}

void Reader::read_chunk(std::uint64_t offset, const Span& content, bool whole) {
  const auto at_chunk = [this, offset](const std::string& why) { fail(offset, why); };
  Fields f(content.data, content.size, "Chunk", at_chunk);
  f.u64();  // message start time
  f.u64();  // message end time
  const std::uint64_t uncompressed_size = f.u64();
  const std::uint32_t uncompressed_crc = f.u32();
  const std::string compression = f.str();
  const std::uint64_t records_size = f.u64();
  // Fields a later version of the specification adds would follow the records.
  if (whole && records_size > f.left()) fail(offset, "the Chunk's records run past the record");
  ++chunks_read_;
  if (!whole) {
    // Cut short: only uncompressed records can be read in part (no CRC to check them by).
    if (compression.empty())
      read_records_of_chunk(offset, f.here(), std::min<std::size_t>(f.left(), records_size), true);
    return;
  }
  const std::uint8_t* records = f.here();
  if (compression == "zstd" || compression == "lz4") {
    if (uncompressed_size > kMaxChunk)
      fail(offset, "the Chunk claims " + std::to_string(uncompressed_size) + " uncompressed bytes");
    std::vector<std::uint8_t> out(static_cast<std::size_t>(uncompressed_size));
    if (compression == "zstd") {
      const std::size_t n = ZSTD_decompress(out.data(), out.size(), records, records_size);
      if (ZSTD_isError(n))
        fail(offset, std::string("zstd chunk does not decompress: ") + ZSTD_getErrorName(n));
      if (n != out.size())
        fail(offset, "zstd chunk decompresses to " + std::to_string(n) + " bytes, not the " +
                         std::to_string(out.size()) + " it claims");
    } else {
      LZ4F_dctx* context = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION)))
        throw std::runtime_error("lz4: cannot create a decompression context");
      const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> guard(
          context, &LZ4F_freeDecompressionContext);
      std::size_t in = 0, produced = 0;
      while (true) {
        std::size_t dst = out.size() - produced, src = records_size - in;
        const std::size_t hint =
            LZ4F_decompress(context, out.data() + produced, &dst, records + in, &src, nullptr);
        if (LZ4F_isError(hint))
          fail(offset, std::string("lz4 chunk does not decompress: ") + LZ4F_getErrorName(hint));
        in += src;
        produced += dst;
        if (hint == 0) break;  // the frame is whole
        if (src == 0 && dst == 0)
          fail(offset, "lz4 chunk decompresses to more than the " + std::to_string(out.size()) +
                           " bytes it claims, or its frame is cut short");
      }
      if (produced != out.size())
        fail(offset, "lz4 chunk decompresses to " + std::to_string(produced) + " bytes, not the " +
                         std::to_string(out.size()) + " it claims");
    }
    decompressed_.push_back(std::move(out));
    records = decompressed_.back().data();
  } else if (!compression.empty()) {
    fail(offset, "unsupported chunk compression '" + compression + "' (zstd, lz4 or none)");
  } else if (uncompressed_size != records_size) {
    fail(offset, "uncompressed Chunk of " + std::to_string(records_size) + " bytes claims " +
                     std::to_string(uncompressed_size));
  }
  const auto size = static_cast<std::size_t>(uncompressed_size);
  if (uncompressed_crc != 0 && crc_of(records, size) != uncompressed_crc)
    fail(offset, "chunk CRC mismatch: the Chunk says " + hex32(uncompressed_crc) + ", its records have " +
                     hex32(crc_of(records, size)));
  read_records_of_chunk(offset, records, size, false);
}

void Reader::read_records_of_chunk(std::uint64_t chunk_offset, const std::uint8_t* records, std::size_t size,
                                   bool cut_short) {
  for (std::size_t pos = 0; pos < size;) {
    const auto at = [&](const std::string& why) {
      fail(chunk_offset, "record at byte " + std::to_string(pos) + " of the Chunk's records: " + why);
    };
    if (size - pos < kRecordHead) {
      if (cut_short) return;
      at("its header runs past the records");
    }
    const std::uint8_t opcode = records[pos];
    const std::uint64_t length = le(records + pos + 1, 8);
    if (length > size - pos - kRecordHead) {
      if (cut_short) return;
      at("it runs past the records");
    }
    const Span content{records + pos + kRecordHead, static_cast<std::size_t>(length)};
    if (opcode == kSchema)
      add_schema(chunk_offset, content);
    else if (opcode == kChannel)
      add_channel(chunk_offset, content);
    else if (opcode == kMessage)
      add_message(chunk_offset, content.data, content.size);
    else
      at("a record of opcode " + std::to_string(opcode) + " has no place in a chunk");
    pos += kRecordHead + length;
  }
}

void Reader::add_schema(std::uint64_t offset, const Span& content) {
  Fields f(content.data, content.size, "Schema",
           [this, offset](const std::string& why) { fail(offset, why); });
  Schema s;
  s.id = f.u16();
  s.name = f.str();
  s.encoding = f.str();
  s.data = f.str();
  if (s.id == 0) fail(offset, "a Schema with id 0 (the id that means 'no schema')");
  const auto [it, added] = schemas_.emplace(s.id, s);
  if (!added && (it->second.name != s.name || it->second.data != s.data))
    fail(offset, "Schema " + std::to_string(s.id) + " given twice with different contents");
}

void Reader::add_channel(std::uint64_t offset, const Span& content) {
  Fields f(content.data, content.size, "Channel",
           [this, offset](const std::string& why) { fail(offset, why); });
  Channel c;
  c.id = f.u16();
  c.schema_id = f.u16();
  c.topic = f.str();
  c.message_encoding = f.str();
  for (Fields entries = f.prefixed32(); !entries.done();) {
    std::string key = entries.str();
    c.metadata[key] = entries.str();
  }
  const auto [it, added] = channels_.emplace(c.id, c);
  if (!added && (it->second.topic != c.topic || it->second.schema_id != c.schema_id))
    fail(offset, "Channel " + std::to_string(c.id) + " given twice with different contents");
  channel_offsets_.emplace(c.id, offset);
}

void Reader::add_message(std::uint64_t offset, const std::uint8_t* content, std::size_t size) {
  if (size < kMessageHead) fail(offset, "Message record too short for its fields");
  MessageView m;
  m.channel_id = static_cast<std::uint16_t>(le(content, 2));
  m.sequence = static_cast<std::uint32_t>(le(content + 2, 4));
  m.log_time = le(content + 6, 8);
  m.publish_time = le(content + 14, 8);
  m.data = content + kMessageHead;
  m.size = size - kMessageHead;
  messages_.push_back(m);
  message_offsets_.push_back(offset);
}

void Reader::check_messages_have_channels() const {
  for (std::size_t i = 0; i < messages_.size(); ++i)
    if (!channels_.count(messages_[i].channel_id))
      fail(message_offsets_[i], "a Message of channel " + std::to_string(messages_[i].channel_id) +
                                    ", which no Channel record defines");
  for (const auto& [id, channel] : channels_)
    if (channel.schema_id != 0 && !schemas_.count(channel.schema_id))
      fail(channel_offsets_.at(id), "Channel " + std::to_string(id) + " ('" + channel.topic +
                                        "') names schema " + std::to_string(channel.schema_id) +
                                        ", which no Schema record defines");
}

}  // namespace ilm::mcap
