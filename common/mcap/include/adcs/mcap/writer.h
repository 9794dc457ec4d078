#pragma once
// adcs::mcap::Writer: writes a chunked, indexed MCAP file. Used from one thread only (the
// recorder's); not thread-safe.
//
// File layout: magic, Header, then the data section (Schema and Channel records as they are added,
// Metadata records, Chunk records each followed by its Message Index records), Data End (with the
// data section's CRC), the summary (Schemas, Channels, Statistics, Chunk Indexes, Metadata
// Indexes, grouped by opcode), the Summary Offsets, Footer (with the summary CRC), magic.
//
// In steady state WriteMessage() does not allocate: the chunk buffer, the compressed buffer and the
// per-channel message indexes keep their capacity from chunk to chunk.

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "adcs/mcap/records.h"

struct ZSTD_CCtx_s;

namespace adcs::mcap {

enum class Compression { kNone, kZstd };

struct WriterOptions {
  // A chunk is closed once its uncompressed records reach this size [bytes].
  std::size_t chunk_size_bytes{1024 * 1024};
  Compression compression{Compression::kZstd};
  int zstd_level{1};  // Fast: the recorder runs beside the loops.
  std::string profile;  // Header profile; "" for none.
  std::string library{"adcs_mcap"};
};

class Writer {
 public:
  // Creates (truncates) `path` and writes the magic and the Header. Throws Error when the file
  // cannot be opened or written.
  explicit Writer(const std::string& path, WriterOptions options = {});
  // Closes the file if Close() was not called; errors are then lost (call Close() to see them).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns the new schema's id (1, 2, ...). Throws after Close() or past 65535 schemas.
  std::uint16_t AddSchema(std::string_view name, std::string_view encoding,
                          std::span<const std::uint8_t> data);
  // Returns the new channel's id (0, 1, ...). schema_id is 0 (no schema) or one AddSchema returned.
  std::uint16_t AddChannel(std::uint16_t schema_id, std::string_view topic,
                           std::string_view message_encoding, const KeyValueMap& metadata = {});
  // Appends one message to the open chunk; writes the chunk when it is full. Throws Error for an
  // unknown channel or a failed write (the writer is then unusable).
  void WriteMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                    std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  void AddMetadata(std::string_view name, const KeyValueMap& metadata);
  // Writes the open chunk, Data End, the summary, the summary offsets and the footer, then closes
  // the file. Throws Error on a failed write (disk full, ...). Idempotent.
  void Close();

  const Statistics& statistics() const { return stats_; }
  const std::string& path() const { return path_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_ns, end_ns, offset, length, message_index_length, compressed_size,
        uncompressed_size;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
  };
  struct MetadataIndexEntry {
    std::uint64_t offset, length;
    std::string name;
  };

  void CheckOpen(const char* what) const;
  // Writes bytes to the file, advancing the offset and the running CRC.
  void Emit(std::span<const std::uint8_t> bytes);
  void EmitRecord(Opcode op, std::span<const std::uint8_t> body);
  void FlushChunk();
  void Fail(const std::string& what);

  std::string path_;
  WriterOptions options_;
  std::FILE* file_{nullptr};
  bool closed_{false};
  std::uint64_t offset_{0};
  std::uint32_t crc_{0};  // Data section CRC, then summary CRC.

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  std::vector<std::uint64_t> channel_counts_;  // By channel id.

  // The open chunk.
  std::vector<std::uint8_t> chunk_;
  std::vector<std::uint8_t> compressed_;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> index_;  // By channel id.
  std::vector<std::uint16_t> chunk_channels_;  // Channels with messages in the open chunk.
  std::uint64_t chunk_start_ns_{0}, chunk_end_ns_{0};
  std::uint64_t chunk_messages_{0};
  std::vector<std::uint8_t> scratch_;  // Record bodies outside chunks.
  ZSTD_CCtx_s* zstd_{nullptr};

  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::vector<MetadataIndexEntry> metadata_indexes_;
};

}  // namespace adcs::mcap
