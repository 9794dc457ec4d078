#include "adcs/mcap/reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>

#include "bytes.h"

namespace adcs::mcap {

using detail::Cursor;
using detail::GetLe;

namespace {

constexpr std::uint64_t kRecordPrefix = 9;
// A chunk's uncompressed size beyond this is taken as damage, not allocated.
constexpr std::uint64_t kMaxUncompressedChunk = std::uint64_t{1} << 32;

std::string At(std::uint64_t offset) { return "at byte " + std::to_string(offset); }

Schema ParseSchema(Cursor& c) {
  Schema s;
  s.id = c.Get<std::uint16_t>("schema id");
  s.name = c.String("schema name");
  s.encoding = c.String("schema encoding");
  const auto n = c.Get<std::uint32_t>("schema data length");
  const auto data = c.Take(n, "schema data");
  s.data.assign(data.begin(), data.end());
  return s;
}

Channel ParseChannel(Cursor& c) {
  Channel ch;
  ch.id = c.Get<std::uint16_t>("channel id");
  ch.schema_id = c.Get<std::uint16_t>("channel schema_id");
  ch.topic = c.String("channel topic");
  ch.message_encoding = c.String("channel message_encoding");
  ch.metadata = c.Map("channel metadata");
  return ch;
}

MessageView ParseMessage(Cursor& c) {
  MessageView m;
  m.channel_id = c.Get<std::uint16_t>("message channel_id");
  m.sequence = c.Get<std::uint32_t>("message sequence");
  m.log_time_ns = c.Get<std::uint64_t>("message log_time");
  m.publish_time_ns = c.Get<std::uint64_t>("message publish_time");
  m.data = c.Rest();
  return m;
}

Statistics ParseStatistics(Cursor& c) {
  Statistics s;
  s.message_count = c.Get<std::uint64_t>("message_count");
  s.schema_count = c.Get<std::uint16_t>("schema_count");
  s.channel_count = c.Get<std::uint32_t>("channel_count");
  s.attachment_count = c.Get<std::uint32_t>("attachment_count");
  s.metadata_count = c.Get<std::uint32_t>("metadata_count");
  s.chunk_count = c.Get<std::uint32_t>("chunk_count");
  s.message_start_time_ns = c.Get<std::uint64_t>("message_start_time");
  s.message_end_time_ns = c.Get<std::uint64_t>("message_end_time");
  const auto n = c.Get<std::uint32_t>("channel_message_counts length");
  Cursor counts(c.Take(n, "channel_message_counts"), c.Offset() - n);
  while (!counts.AtEnd()) {
    const auto id = counts.Get<std::uint16_t>("channel_message_counts channel id");
    s.channel_message_counts[id] = counts.Get<std::uint64_t>("channel_message_counts count");
  }
  return s;
}

}  // namespace

Reader::Reader(const std::string& path) : path_(path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error("mcap reader: cannot open " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw Error("mcap reader: cannot stat " + path + ": " + std::strerror(err));
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  if (size_ > 0) {
    void* map = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      throw Error("mcap reader: cannot map " + path + ": " + std::strerror(err));
    }
    data_ = static_cast<const std::uint8_t*>(map);
  }
  ::close(fd);
}

Reader::~Reader() {
  if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

void Reader::ReadChunk(std::span<const std::uint8_t> body, std::uint64_t offset,
                       const MessageCallback& on_message, ReadResult& result) {
  Cursor c(body, offset + kRecordPrefix);
  c.Get<std::uint64_t>("chunk message_start_time");
  c.Get<std::uint64_t>("chunk message_end_time");
  const auto uncompressed_size = c.Get<std::uint64_t>("chunk uncompressed_size");
  const auto crc = c.Get<std::uint32_t>("chunk uncompressed_crc");
  const std::string compression = c.String("chunk compression");
  const auto records_length = c.Get<std::uint64_t>("chunk records length");
  const std::uint64_t records_offset = c.Offset();
  const auto records = c.Take(records_length, "chunk records");

  std::span<const std::uint8_t> data;
  if (compression.empty()) {
    if (uncompressed_size != records.size()) {
      throw Error("uncompressed chunk of " + std::to_string(records.size()) +
                      " bytes says uncompressed_size " + std::to_string(uncompressed_size),
                  offset);
    }
    data = records;
  } else if (compression == "zstd") {
    if (uncompressed_size > kMaxUncompressedChunk) {
      throw Error("uncompressed_size " + std::to_string(uncompressed_size) + " beyond the limit " +
                      std::to_string(kMaxUncompressedChunk),
                  offset);
    }
    decompressed_.resize(uncompressed_size);
    const std::size_t n = ZSTD_decompress(decompressed_.data(), decompressed_.size(),
                                          records.data(), records.size());
    if (ZSTD_isError(n) != 0U) {
      throw Error(std::string("zstd decompression failed: ") + ZSTD_getErrorName(n) + " (" +
                      At(records_offset) + ")",
                  offset);
    }
    if (n != uncompressed_size) {
      throw Error("zstd gave " + std::to_string(n) + " bytes, the chunk says " +
                      std::to_string(uncompressed_size),
                  offset);
    }
    data = decompressed_;
  } else {
    throw Error("compression \"" + compression + "\" is not supported (none and zstd are)",
                offset);
  }
  if (crc != 0) {
    const std::uint32_t actual = Crc32Update(0, data);
    if (actual != crc) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "CRC of the uncompressed records is 0x%08x, the chunk says 0x%08x",
                    actual, crc);
      throw Error(buf, offset);
    }
  }
  ++result.chunks;

  // Inner records; offsets in messages are those of the uncompressed records.
  std::uint64_t pos = 0;
  while (pos < data.size()) {
    const std::string where = "at byte " + std::to_string(pos) + " of the uncompressed records";
    if (data.size() - pos < kRecordPrefix) throw Error("record prefix cut " + where, offset);
    const std::uint8_t op = data[pos];
    const auto length = GetLe<std::uint64_t>(data.data() + pos + 1);
    if (length > data.size() - pos - kRecordPrefix) {
      throw Error(OpcodeName(op) + " record " + where + " runs past the chunk's end", offset);
    }
    Cursor inner(data.subspan(pos + kRecordPrefix, length), offset);
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        Schema s = ParseSchema(inner);
        if (s.id != 0) schemas_[s.id] = std::move(s);
        break;
      }
      case Opcode::kChannel: {
        Channel ch = ParseChannel(inner);
        channels_[ch.id] = std::move(ch);
        break;
      }
      case Opcode::kMessage: {
        MessageView m = ParseMessage(inner);
        if (channels_.count(m.channel_id) == 0) {
          throw Error("message " + where + " on channel " + std::to_string(m.channel_id) +
                          ", which no channel record defined before it",
                      offset);
        }
        m.record_offset = offset;
        ++result.messages;
        if (on_message) on_message(m);
        break;
      }
      default:
        if (op == 0) throw Error("invalid opcode 0x00 " + where, offset);
        ++result.skipped_records;
        break;
    }
    pos += kRecordPrefix + length;
  }
}

ReadResult Reader::ReadMessages(const MessageCallback& on_message) {
  schemas_.clear();
  channels_.clear();
  metadata_.clear();
  statistics_.reset();
  chunk_index_count_ = 0;

  ReadResult r;
  auto stop = [&](std::uint64_t at, const std::string& why) {
    r.stop_offset = at;
    r.reason = At(at) + ", " + why;
    return r;
  };
  if (size_ < sizeof kMagic || std::memcmp(data_, kMagic, sizeof kMagic) != 0) {
    return stop(0, "not an MCAP file: the leading magic is missing");
  }
  std::uint64_t pos = sizeof kMagic;
  std::uint32_t data_crc = Crc32Update(0, kMagic);
  std::uint32_t summary_crc = 0;
  bool in_summary = false;
  bool saw_header = false;
  while (true) {
    if (pos == size_) {
      return stop(pos, std::string("truncated: the file ends in the ") +
                           (in_summary ? "summary" : "data section") + ", before the footer");
    }
    if (size_ - pos < kRecordPrefix) {
      return stop(pos, "truncated: a record prefix needs 9 bytes, the file has " +
                           std::to_string(size_ - pos) + " left");
    }
    const std::uint8_t op = data_[pos];
    const auto length = GetLe<std::uint64_t>(data_ + pos + 1);
    if (length > size_ - pos - kRecordPrefix) {
      return stop(pos, OpcodeName(op) + " record: content length " + std::to_string(length) +
                           " runs past the end of the file (" + std::to_string(size_) +
                           " bytes; truncated?)");
    }
    const std::span<const std::uint8_t> record(data_ + pos, kRecordPrefix + length);
    const auto body = record.subspan(kRecordPrefix);
    if (!saw_header && op != static_cast<std::uint8_t>(Opcode::kHeader)) {
      return stop(pos, "the first record is " + OpcodeName(op) + ", not a header");
    }
    Cursor c(body, pos + kRecordPrefix);
    try {
      switch (static_cast<Opcode>(op)) {
        case Opcode::kHeader:
          if (saw_header) throw Error("a second header");
          c.String("header profile");
          c.String("header library");
          saw_header = true;
          break;
        case Opcode::kSchema: {
          Schema s = ParseSchema(c);
          if (s.id != 0 && !in_summary) schemas_[s.id] = std::move(s);
          break;
        }
        case Opcode::kChannel: {
          Channel ch = ParseChannel(c);
          if (!in_summary) channels_[ch.id] = std::move(ch);
          break;
        }
        case Opcode::kMessage: {
          if (in_summary) throw Error("a message in the summary section");
          MessageView m = ParseMessage(c);
          if (channels_.count(m.channel_id) == 0) {
            throw Error("message on channel " + std::to_string(m.channel_id) +
                        ", which no channel record defined before it");
          }
          m.record_offset = pos;
          ++r.messages;
          if (on_message) on_message(m);
          break;
        }
        case Opcode::kChunk:
          if (in_summary) throw Error("a chunk in the summary section");
          ReadChunk(body, pos, on_message, r);
          break;
        case Opcode::kAttachment: {
          c.Get<std::uint64_t>("attachment log_time");
          c.Get<std::uint64_t>("attachment create_time");
          c.String("attachment name");
          c.String("attachment media_type");
          const auto n = c.Get<std::uint64_t>("attachment data length");
          c.Take(n, "attachment data");
          const std::uint64_t covered = c.Offset() - (pos + kRecordPrefix);
          const auto crc = c.Get<std::uint32_t>("attachment crc");
          if (crc != 0 && Crc32Update(0, body.first(covered)) != crc) {
            throw Error("attachment CRC does not match");
          }
          break;
        }
        case Opcode::kMetadata: {
          Metadata m;
          m.name = c.String("metadata name");
          m.metadata = c.Map("metadata metadata");
          if (!in_summary) metadata_.push_back(std::move(m));
          break;
        }
        case Opcode::kStatistics:
          statistics_ = ParseStatistics(c);
          break;
        case Opcode::kChunkIndex:
          ++chunk_index_count_;
          break;
        case Opcode::kDataEnd: {
          if (in_summary) throw Error("a second data end");
          const auto crc = c.Get<std::uint32_t>("data end data_section_crc");
          if (crc != 0 && crc != data_crc) {
            char buf[96];
            std::snprintf(buf, sizeof buf,
                          "data section CRC is 0x%08x, the data end record says 0x%08x", data_crc,
                          crc);
            throw Error(buf);
          }
          in_summary = true;
          r.summary_read = true;
          break;
        }
        case Opcode::kFooter: {
          c.Get<std::uint64_t>("footer summary_start");
          c.Get<std::uint64_t>("footer summary_offset_start");
          const std::uint64_t covered = kRecordPrefix + 16;
          const auto crc = c.Get<std::uint32_t>("footer summary_crc");
          // A file without Data End is valid; then the summary CRC starts after the header.
          summary_crc = Crc32Update(summary_crc, record.first(covered));
          if (crc != 0 && in_summary && crc != summary_crc) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "summary CRC is 0x%08x, the footer says 0x%08x",
                          summary_crc, crc);
            throw Error(buf);
          }
          const std::uint64_t end = pos + record.size();
          if (size_ - end < sizeof kMagic) {
            return stop(end, "truncated: the trailing magic is cut");
          }
          if (std::memcmp(data_ + end, kMagic, sizeof kMagic) != 0) {
            return stop(end, "the trailing magic is wrong");
          }
          if (size_ - end != sizeof kMagic) {
            return stop(end + sizeof kMagic, std::to_string(size_ - end - sizeof kMagic) +
                                                 " bytes after the trailing magic");
          }
          r.complete = true;
          r.stop_offset = size_;
          return r;
        }
        case Opcode::kMessageIndex:
        case Opcode::kAttachmentIndex:
        case Opcode::kMetadataIndex:
        case Opcode::kSummaryOffset:
          break;
        default:
          if (op == 0) throw Error("invalid opcode 0x00");
          ++r.skipped_records;  // Unknown or private record: skipped, per the specification.
          break;
      }
    } catch (const Error& e) {
      return stop(pos, OpcodeName(op) + " record: " + e.what());
    }
    if (in_summary) {
      if (op != static_cast<std::uint8_t>(Opcode::kDataEnd)) {
        summary_crc = Crc32Update(summary_crc, record);
      }
    } else {
      data_crc = Crc32Update(data_crc, record);
    }
    pos += record.size();
  }
}

void ThrowUnlessComplete(const ReadResult& result) {
  if (!result.complete) throw Error("mcap: " + result.reason, result.stop_offset);
}

}  // namespace adcs::mcap
