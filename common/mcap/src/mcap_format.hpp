#pragma once
// What the MCAP reader and writer share of the format (mcap.dev specification): the record
// opcodes and the magic. Private to ilm_mcap.

#include <cstdint>

namespace ilm::mcap::format {

// Record opcodes (specification, "Records"): those the writer writes, plus those only other
// writers use (the reader skips what it does not need).
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

inline constexpr std::uint8_t kMagic[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

}  // namespace ilm::mcap::format
