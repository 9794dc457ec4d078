#include "adcs/mcap/records.h"

#include <array>
#include <cstdio>

namespace adcs::mcap {

std::string OpcodeName(std::uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader: return "header";
    case Opcode::kFooter: return "footer";
    case Opcode::kSchema: return "schema";
    case Opcode::kChannel: return "channel";
    case Opcode::kMessage: return "message";
    case Opcode::kChunk: return "chunk";
    case Opcode::kMessageIndex: return "message index";
    case Opcode::kChunkIndex: return "chunk index";
    case Opcode::kAttachment: return "attachment";
    case Opcode::kAttachmentIndex: return "attachment index";
    case Opcode::kStatistics: return "statistics";
    case Opcode::kMetadata: return "metadata";
    case Opcode::kMetadataIndex: return "metadata index";
    case Opcode::kSummaryOffset: return "summary offset";
    case Opcode::kDataEnd: return "data end";
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "unknown 0x%02x", opcode);
  return buf;
}

namespace {
constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrcTable = MakeCrcTable();
}  // namespace

std::uint32_t Crc32Update(std::uint32_t crc, std::span<const std::uint8_t> bytes) {
  std::uint32_t c = ~crc;
  for (const std::uint8_t b : bytes) c = kCrcTable[(c ^ b) & 0xFFU] ^ (c >> 8);
  return ~c;
}

}  // namespace adcs::mcap
