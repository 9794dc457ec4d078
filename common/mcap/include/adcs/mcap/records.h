#pragma once
// The MCAP records adcs_mcap writes and reads (MCAP format specification, major version 0).
// Every multi-byte field is little-endian; strings, maps and arrays carry a uint32 byte length.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace adcs::mcap {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': at the start and at the end of every file.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

// Record opcodes. 0x00 is invalid; 0x80-0xFF are private records, which readers skip.
enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Name of an opcode for error messages ("chunk", "message index", "unknown 0x42").
std::string OpcodeName(std::uint8_t opcode);

// A bad file, a failed write or a misuse of the writer. offset() is the byte offset from the start
// of the file of the record (or field) at fault, when there is one.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  Error(const std::string& what, std::uint64_t offset)
      : std::runtime_error(what), offset_(offset) {}
  std::optional<std::uint64_t> offset() const { return offset_; }

 private:
  std::optional<std::uint64_t> offset_;
};

using KeyValueMap = std::map<std::string, std::string>;

struct Schema {
  std::uint16_t id{};
  std::string name;
  std::string encoding;  // "" means no schema: data is empty.
  std::vector<std::uint8_t> data;
};

struct Channel {
  std::uint16_t id{};
  std::uint16_t schema_id{};  // 0: no schema.
  std::string topic;
  std::string message_encoding;
  KeyValueMap metadata;
};

// One message as the reader hands it out. data points into the reader's buffers: valid only
// during the callback.
struct MessageView {
  std::uint16_t channel_id{};
  std::uint32_t sequence{};
  std::uint64_t log_time_ns{};
  std::uint64_t publish_time_ns{};
  std::span<const std::uint8_t> data;
  std::uint64_t record_offset{};  // Offset of the message's chunk record (or the message record).
};

struct Metadata {
  std::string name;
  KeyValueMap metadata;
};

struct Statistics {
  std::uint64_t message_count{};
  std::uint16_t schema_count{};
  std::uint32_t channel_count{};
  std::uint32_t attachment_count{};
  std::uint32_t metadata_count{};
  std::uint32_t chunk_count{};
  std::uint64_t message_start_time_ns{};  // Zero when the file has no messages.
  std::uint64_t message_end_time_ns{};
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), the same as zlib's crc32().
// Crc32Update(Crc32Update(0, a), b) == Crc32 of a followed by b.
std::uint32_t Crc32Update(std::uint32_t crc, std::span<const std::uint8_t> bytes);

}  // namespace adcs::mcap
