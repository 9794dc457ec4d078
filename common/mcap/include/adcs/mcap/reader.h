#pragma once
// adcs::mcap::Reader: reads an MCAP file front to back (the file is memory-mapped), checking the
// magic, the Header, each chunk's CRC, the Data End CRC, the summary CRC and the Footer. It reads
// what other writers produce too: messages outside chunks, unknown and private records (skipped,
// per the specification), attachments (their CRC is checked, their data skipped).
//
// A damaged file (truncated, a bad CRC, a record longer than the file, an unparsable field) does
// not throw from ReadMessages(): every message before the damage is handed out, and the result
// says where reading stopped and why. A damaged chunk's messages are not handed out.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "adcs/mcap/records.h"

namespace adcs::mcap {

struct ReadResult {
  bool complete{false};         // Every record up to the trailing magic read, every CRC checked.
  std::uint64_t stop_offset{};  // Where reading stopped: the file size when complete.
  std::string reason;           // Empty when complete; else "at byte N, chunk record: ...".
  std::uint64_t messages{};     // Messages handed out.
  std::uint64_t chunks{};       // Chunks read (CRC checked).
  std::uint64_t skipped_records{};  // Unknown or private records skipped.
  bool summary_read{false};     // The summary section was read (so statistics() may be set).
};

class Reader {
 public:
  // Maps `path`. Throws Error when it cannot be opened. The file is not parsed until
  // ReadMessages().
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  using MessageCallback = std::function<void(const MessageView&)>;
  // Reads the whole file in file order, calling on_message for each message (may be empty).
  // Fills schemas(), channels(), metadata() and statistics() on the way. Can be called again.
  ReadResult ReadMessages(const MessageCallback& on_message);

  std::uint64_t file_size() const { return size_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::vector<Metadata>& metadata() const { return metadata_; }
  // The Statistics record of the summary, when the file has one and it was reached.
  const std::optional<Statistics>& statistics() const { return statistics_; }
  std::uint64_t chunk_index_count() const { return chunk_index_count_; }

 private:
  // Reads one chunk record's body (CRC, decompression, inner records).
  void ReadChunk(std::span<const std::uint8_t> body, std::uint64_t offset,
                 const MessageCallback& on_message, ReadResult& result);

  std::string path_;
  const std::uint8_t* data_{nullptr};
  std::uint64_t size_{0};
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<Metadata> metadata_;
  std::optional<Statistics> statistics_;
  std::uint64_t chunk_index_count_{0};
  std::vector<std::uint8_t> decompressed_;
};

// Throws Error(result.reason, result.stop_offset) unless result.complete.
void ThrowUnlessComplete(const ReadResult& result);

}  // namespace adcs::mcap
