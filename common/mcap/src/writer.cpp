#include "adcs/mcap/writer.h"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "bytes.h"

namespace adcs::mcap {

using detail::PatchU64;
using detail::PutBytes;
using detail::PutLe;
using detail::PutMap;
using detail::PutString;

namespace {
constexpr std::size_t kRecordPrefix = 9;  // Opcode and uint64 content length.
constexpr std::size_t kMessageFixed = 2 + 4 + 8 + 8;
}  // namespace

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw Error("mcap writer: cannot create " + path + ": " + std::strerror(errno));
  }
  try {
    if (options_.compression == Compression::kZstd) {
      zstd_ = ZSTD_createCCtx();
      if (zstd_ == nullptr) Fail("cannot create a zstd context");
      ZSTD_CCtx_setParameter(zstd_, ZSTD_c_compressionLevel, options_.zstd_level);
    }
    chunk_.reserve(options_.chunk_size_bytes + 4096);
    Emit(kMagic);
    scratch_.clear();
    PutString(scratch_, options_.profile);
    PutString(scratch_, options_.library);
    EmitRecord(Opcode::kHeader, scratch_);
  } catch (...) {
    if (file_ != nullptr) std::fclose(file_);
    ZSTD_freeCCtx(zstd_);
    throw;
  }
}

Writer::~Writer() {
  try {
    Close();
  } catch (const Error&) {
    // Close() reports errors; a destructor cannot.
  }
  if (file_ != nullptr) std::fclose(file_);
  ZSTD_freeCCtx(zstd_);
}

void Writer::Fail(const std::string& what) {
  const std::string message = "mcap writer: " + path_ + " at byte " + std::to_string(offset_) +
                              ": " + what;
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  closed_ = true;
  throw Error(message, offset_);
}

void Writer::CheckOpen(const char* what) const {
  if (closed_) throw Error(std::string("mcap writer: ") + what + " after Close() on " + path_);
}

void Writer::Emit(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    Fail(std::string("write failed: ") + std::strerror(errno));
  }
  offset_ += bytes.size();
  crc_ = Crc32Update(crc_, bytes);
}

void Writer::EmitRecord(Opcode op, std::span<const std::uint8_t> body) {
  std::uint8_t prefix[kRecordPrefix];
  prefix[0] = static_cast<std::uint8_t>(op);
  for (std::size_t i = 0; i < 8; ++i) {
    prefix[1 + i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(body.size()) >> (8 * i));
  }
  Emit(prefix);
  Emit(body);
}

std::uint16_t Writer::AddSchema(std::string_view name, std::string_view encoding,
                                std::span<const std::uint8_t> data) {
  CheckOpen("AddSchema");
  if (schemas_.size() >= 0xFFFE) throw Error("mcap writer: too many schemas in " + path_);
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::string(name),
           std::string(encoding), {data.begin(), data.end()}};
  scratch_.clear();
  PutLe<std::uint16_t>(scratch_, s.id);
  PutString(scratch_, s.name);
  PutString(scratch_, s.encoding);
  PutLe<std::uint32_t>(scratch_, static_cast<std::uint32_t>(s.data.size()));
  PutBytes(scratch_, s.data);
  EmitRecord(Opcode::kSchema, scratch_);
  schemas_.push_back(std::move(s));
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, std::string_view topic,
                                 std::string_view message_encoding, const KeyValueMap& metadata) {
  CheckOpen("AddChannel");
  if (schema_id > schemas_.size()) {
    throw Error("mcap writer: channel " + std::string(topic) + " names schema " +
                std::to_string(schema_id) + ", which was not added");
  }
  if (channels_.size() >= 0xFFFF) throw Error("mcap writer: too many channels in " + path_);
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, std::string(topic),
            std::string(message_encoding), metadata};
  scratch_.clear();
  PutLe<std::uint16_t>(scratch_, c.id);
  PutLe<std::uint16_t>(scratch_, c.schema_id);
  PutString(scratch_, c.topic);
  PutString(scratch_, c.message_encoding);
  PutMap(scratch_, c.metadata);
  EmitRecord(Opcode::kChannel, scratch_);
  channels_.push_back(std::move(c));
  channel_counts_.push_back(0);
  index_.emplace_back();
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return channels_.back().id;
}

void Writer::WriteMessage(std::uint16_t channel_id, std::uint32_t sequence,
                          std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                          std::span<const std::uint8_t> data) {
  CheckOpen("WriteMessage");
  if (channel_id >= channels_.size()) {
    throw Error("mcap writer: message on channel " + std::to_string(channel_id) +
                ", which was not added");
  }
  auto& index = index_[channel_id];
  if (index.empty()) chunk_channels_.push_back(channel_id);
  index.emplace_back(log_time_ns, chunk_.size());

  chunk_.push_back(static_cast<std::uint8_t>(Opcode::kMessage));
  PutLe<std::uint64_t>(chunk_, kMessageFixed + data.size());
  PutLe<std::uint16_t>(chunk_, channel_id);
  PutLe<std::uint32_t>(chunk_, sequence);
  PutLe<std::uint64_t>(chunk_, log_time_ns);
  PutLe<std::uint64_t>(chunk_, publish_time_ns);
  PutBytes(chunk_, data);

  if (chunk_messages_ == 0) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  } else {
    chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
    chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  }
  ++chunk_messages_;
  if (stats_.message_count == 0) {
    stats_.message_start_time_ns = stats_.message_end_time_ns = log_time_ns;
  } else {
    stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, log_time_ns);
    stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, log_time_ns);
  }
  ++stats_.message_count;
  ++channel_counts_[channel_id];

  if (chunk_.size() >= options_.chunk_size_bytes) FlushChunk();
}

void Writer::AddMetadata(std::string_view name, const KeyValueMap& metadata) {
  CheckOpen("AddMetadata");
  scratch_.clear();
  PutString(scratch_, name);
  PutMap(scratch_, metadata);
  const std::uint64_t at = offset_;
  EmitRecord(Opcode::kMetadata, scratch_);
  metadata_indexes_.push_back({at, offset_ - at, std::string(name)});
  ++stats_.metadata_count;
}

void Writer::FlushChunk() {
  if (chunk_messages_ == 0) return;
  const std::uint32_t crc = Crc32Update(0, chunk_);
  std::span<const std::uint8_t> records = chunk_;
  const char* compression = "";
  if (zstd_ != nullptr) {
    compressed_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress2(zstd_, compressed_.data(), compressed_.size(),
                                         chunk_.data(), chunk_.size());
    if (ZSTD_isError(n) != 0U) Fail(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    records = std::span<const std::uint8_t>(compressed_.data(), n);
    compression = "zstd";
  }
  scratch_.clear();
  PutLe<std::uint64_t>(scratch_, chunk_start_ns_);
  PutLe<std::uint64_t>(scratch_, chunk_end_ns_);
  PutLe<std::uint64_t>(scratch_, chunk_.size());
  PutLe<std::uint32_t>(scratch_, crc);
  PutString(scratch_, compression);
  PutLe<std::uint64_t>(scratch_, records.size());
  const std::uint64_t chunk_offset = offset_;
  std::uint8_t prefix[kRecordPrefix];
  prefix[0] = static_cast<std::uint8_t>(Opcode::kChunk);
  const std::uint64_t content = scratch_.size() + records.size();
  for (std::size_t i = 0; i < 8; ++i) prefix[1 + i] = static_cast<std::uint8_t>(content >> (8 * i));
  Emit(prefix);
  Emit(scratch_);
  Emit(records);

  ChunkIndexEntry entry{chunk_start_ns_, chunk_end_ns_, chunk_offset, offset_ - chunk_offset, 0,
                        records.size(), chunk_.size(), {}};
  const std::uint64_t index_start = offset_;
  std::sort(chunk_channels_.begin(), chunk_channels_.end());
  for (const std::uint16_t id : chunk_channels_) {
    auto& index = index_[id];
    entry.message_index_offsets.emplace_back(id, offset_);
    scratch_.clear();
    PutLe<std::uint16_t>(scratch_, id);
    PutLe<std::uint32_t>(scratch_, static_cast<std::uint32_t>(index.size() * 16));
    for (const auto& [t, at] : index) {
      PutLe<std::uint64_t>(scratch_, t);
      PutLe<std::uint64_t>(scratch_, at);
    }
    EmitRecord(Opcode::kMessageIndex, scratch_);
    index.clear();
  }
  entry.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(entry));
  ++stats_.chunk_count;

  chunk_.clear();
  chunk_channels_.clear();
  chunk_messages_ = 0;
}

void Writer::Close() {
  if (closed_) return;
  FlushChunk();
  // Data End carries the CRC of every byte before it.
  scratch_.clear();
  PutLe<std::uint32_t>(scratch_, crc_);
  EmitRecord(Opcode::kDataEnd, scratch_);

  crc_ = 0;  // From here: the summary CRC.
  const std::uint64_t summary_start = offset_;
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& write_all) {
    const std::uint64_t start = offset_;
    write_all();
    if (offset_ != start) groups.push_back({op, start, offset_ - start});
  };
  group(Opcode::kSchema, [&] {
    for (const Schema& s : schemas_) {
      scratch_.clear();
      PutLe<std::uint16_t>(scratch_, s.id);
      PutString(scratch_, s.name);
      PutString(scratch_, s.encoding);
      PutLe<std::uint32_t>(scratch_, static_cast<std::uint32_t>(s.data.size()));
      PutBytes(scratch_, s.data);
      EmitRecord(Opcode::kSchema, scratch_);
    }
  });
  group(Opcode::kChannel, [&] {
    for (const Channel& c : channels_) {
      scratch_.clear();
      PutLe<std::uint16_t>(scratch_, c.id);
      PutLe<std::uint16_t>(scratch_, c.schema_id);
      PutString(scratch_, c.topic);
      PutString(scratch_, c.message_encoding);
      PutMap(scratch_, c.metadata);
      EmitRecord(Opcode::kChannel, scratch_);
    }
  });
  stats_.channel_message_counts.clear();
  for (std::size_t id = 0; id < channel_counts_.size(); ++id) {
    stats_.channel_message_counts[static_cast<std::uint16_t>(id)] = channel_counts_[id];
  }
  group(Opcode::kStatistics, [&] {
    scratch_.clear();
    PutLe<std::uint64_t>(scratch_, stats_.message_count);
    PutLe<std::uint16_t>(scratch_, stats_.schema_count);
    PutLe<std::uint32_t>(scratch_, stats_.channel_count);
    PutLe<std::uint32_t>(scratch_, stats_.attachment_count);
    PutLe<std::uint32_t>(scratch_, stats_.metadata_count);
    PutLe<std::uint32_t>(scratch_, stats_.chunk_count);
    PutLe<std::uint64_t>(scratch_, stats_.message_start_time_ns);
    PutLe<std::uint64_t>(scratch_, stats_.message_end_time_ns);
    PutLe<std::uint32_t>(scratch_,
                         static_cast<std::uint32_t>(stats_.channel_message_counts.size() * 10));
    for (const auto& [id, n] : stats_.channel_message_counts) {
      PutLe<std::uint16_t>(scratch_, id);
      PutLe<std::uint64_t>(scratch_, n);
    }
    EmitRecord(Opcode::kStatistics, scratch_);
  });
  group(Opcode::kChunkIndex, [&] {
    for (const ChunkIndexEntry& e : chunk_indexes_) {
      scratch_.clear();
      PutLe<std::uint64_t>(scratch_, e.start_ns);
      PutLe<std::uint64_t>(scratch_, e.end_ns);
      PutLe<std::uint64_t>(scratch_, e.offset);
      PutLe<std::uint64_t>(scratch_, e.length);
      PutLe<std::uint32_t>(scratch_, static_cast<std::uint32_t>(e.message_index_offsets.size() * 10));
      for (const auto& [id, at] : e.message_index_offsets) {
        PutLe<std::uint16_t>(scratch_, id);
        PutLe<std::uint64_t>(scratch_, at);
      }
      PutLe<std::uint64_t>(scratch_, e.message_index_length);
      PutString(scratch_, zstd_ != nullptr ? "zstd" : "");
      PutLe<std::uint64_t>(scratch_, e.compressed_size);
      PutLe<std::uint64_t>(scratch_, e.uncompressed_size);
      EmitRecord(Opcode::kChunkIndex, scratch_);
    }
  });
  group(Opcode::kMetadataIndex, [&] {
    for (const MetadataIndexEntry& e : metadata_indexes_) {
      scratch_.clear();
      PutLe<std::uint64_t>(scratch_, e.offset);
      PutLe<std::uint64_t>(scratch_, e.length);
      PutString(scratch_, e.name);
      EmitRecord(Opcode::kMetadataIndex, scratch_);
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    scratch_.clear();
    PutLe<std::uint8_t>(scratch_, static_cast<std::uint8_t>(g.op));
    PutLe<std::uint64_t>(scratch_, g.start);
    PutLe<std::uint64_t>(scratch_, g.length);
    EmitRecord(Opcode::kSummaryOffset, scratch_);
  }
  // Footer: the summary CRC covers the summary, the summary offsets and the footer up to and
  // including summary_offset_start.
  scratch_.clear();
  scratch_.push_back(static_cast<std::uint8_t>(Opcode::kFooter));
  PutLe<std::uint64_t>(scratch_, 8 + 8 + 4);
  PutLe<std::uint64_t>(scratch_, summary_start);
  PutLe<std::uint64_t>(scratch_, summary_offset_start);
  Emit(scratch_);
  scratch_.clear();
  PutLe<std::uint32_t>(scratch_, crc_);
  Emit(scratch_);
  Emit(kMagic);

  if (std::fflush(file_) != 0) Fail(std::string("flush failed: ") + std::strerror(errno));
  const int rc = std::fclose(file_);
  file_ = nullptr;
  closed_ = true;
  if (rc != 0) throw Error("mcap writer: closing " + path_ + " failed: " + std::strerror(errno));
}

}  // namespace adcs::mcap
