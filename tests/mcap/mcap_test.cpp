// adcs_mcap: round trips, CRCs, damaged files (truncation, flipped bytes, unknown records), the
// CAN payload and candump text.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "adcs/mcap/can_frame.h"
#include "adcs/mcap/reader.h"
#include "adcs/mcap/writer.h"

namespace adcs::mcap {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Sent {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time_ns, publish_time_ns;
  Bytes data;
  bool operator==(const Sent&) const = default;
};

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("adcs_mcap_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

Bytes ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteFile(const std::string& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::span<const std::uint8_t> AsBytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// Writes three channels (two schemas, one CAN) and `n` messages of varying size in small chunks;
// returns what was sent.
std::vector<Sent> WriteSample(const std::string& path, Compression compression, int n,
                              Statistics* stats = nullptr) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = 8 * 1024;
  Writer writer(path, options);
  const auto s1 = writer.AddSchema("adcs::RigState", "ros2idl", AsBytes("struct RigState {};"));
  const auto s2 = writer.AddSchema("adcs::WheelCmd", "ros2idl", AsBytes("struct WheelCmd {};"));
  const std::uint16_t ids[3] = {writer.AddChannel(s1, "rig/state", "cdr", {{"k", "v"}}),
                                writer.AddChannel(s2, "rig/wheel_cmd", "cdr"),
                                writer.AddChannel(0, "can/vcan0", kCanMessageEncoding,
                                                  {{kCanIfnameKey, "vcan0"}})};
  writer.AddMetadata("run", {{"scenario", "unit"}});
  std::vector<Sent> sent;
  for (int i = 0; i < n; ++i) {
    Sent m{ids[i % 3], static_cast<std::uint32_t>(i), 1'000'000'000ULL + 1000ULL * i,
           2'000'000'000ULL + 1000ULL * i, Bytes(static_cast<std::size_t>(i % 50))};
    for (std::size_t k = 0; k < m.data.size(); ++k) m.data[k] = static_cast<std::uint8_t>(i * 7 + k);
    writer.WriteMessage(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
    sent.push_back(std::move(m));
  }
  writer.Close();
  if (stats != nullptr) *stats = writer.statistics();
  return sent;
}

struct Read {
  ReadResult result;
  std::vector<Sent> messages;
  std::vector<std::uint64_t> chunk_offsets;  // Distinct, in file order.
};

Read ReadAll(const std::string& path) {
  Reader reader(path);
  Read out;
  out.result = reader.ReadMessages([&](const MessageView& m) {
    out.messages.push_back({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns,
                            Bytes(m.data.begin(), m.data.end())});
    if (out.chunk_offsets.empty() || out.chunk_offsets.back() != m.record_offset) {
      out.chunk_offsets.push_back(m.record_offset);
    }
  });
  return out;
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EveryMessageBackInOrderAndStatisticsEqualTheCounts) {
  const std::string path = TempPath("roundtrip.mcap");
  Statistics written;
  const auto sent = WriteSample(path, GetParam(), 6000, &written);

  Reader reader(path);
  std::vector<Sent> got;
  std::map<std::uint16_t, std::uint64_t> counts;
  const ReadResult r = reader.ReadMessages([&](const MessageView& m) {
    got.push_back({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns,
                   Bytes(m.data.begin(), m.data.end())});
    ++counts[m.channel_id];
  });
  EXPECT_TRUE(r.complete) << r.reason;
  EXPECT_EQ(r.stop_offset, reader.file_size());
  EXPECT_TRUE(r.summary_read);
  EXPECT_EQ(r.skipped_records, 0U);
  ASSERT_EQ(got.size(), sent.size());
  EXPECT_TRUE(got == sent);

  EXPECT_GT(written.chunk_count, 5U);
  EXPECT_EQ(r.chunks, written.chunk_count);
  EXPECT_EQ(reader.chunk_index_count(), written.chunk_count);
  ASSERT_TRUE(reader.statistics().has_value());
  const Statistics& s = *reader.statistics();
  EXPECT_EQ(s.message_count, sent.size());
  EXPECT_EQ(s.channel_message_counts, counts);
  EXPECT_EQ(s.chunk_count, written.chunk_count);
  EXPECT_EQ(s.schema_count, 2U);
  EXPECT_EQ(s.channel_count, 3U);
  EXPECT_EQ(s.metadata_count, 1U);
  EXPECT_EQ(s.message_start_time_ns, sent.front().log_time_ns);
  EXPECT_EQ(s.message_end_time_ns, sent.back().log_time_ns);

  ASSERT_EQ(reader.schemas().size(), 2U);
  EXPECT_EQ(reader.schemas().at(1).name, "adcs::RigState");
  EXPECT_EQ(reader.schemas().at(2).encoding, "ros2idl");
  ASSERT_EQ(reader.channels().size(), 3U);
  EXPECT_EQ(reader.channels().at(0).metadata.at("k"), "v");
  EXPECT_EQ(reader.channels().at(2).metadata.at(kCanIfnameKey), "vcan0");
  EXPECT_EQ(reader.channels().at(1).schema_id, 2U);
  ASSERT_EQ(reader.metadata().size(), 1U);
  EXPECT_EQ(reader.metadata()[0].metadata.at("scenario"), "unit");

  // Reading twice gives the same.
  EXPECT_EQ(ReadAll(path).messages.size(), sent.size());
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd),
                         [](const auto& p) {
                           return p.param == Compression::kNone ? "none" : "zstd";
                         });

TEST(McapWriter, EmptyFileIsComplete) {
  const std::string path = TempPath("empty.mcap");
  { Writer writer(path); }  // The destructor closes.
  const Read r = ReadAll(path);
  EXPECT_TRUE(r.result.complete) << r.result.reason;
  EXPECT_TRUE(r.messages.empty());
  std::filesystem::remove(path);
}

TEST(McapWriter, MisuseAndFailedWritesThrow) {
  const std::string path = TempPath("misuse.mcap");
  Writer writer(path);
  EXPECT_THROW(writer.WriteMessage(0, 0, 0, 0, {}), Error);
  EXPECT_THROW(writer.AddChannel(3, "t", "cdr"), Error);
  writer.Close();
  EXPECT_THROW(writer.AddSchema("s", "", {}), Error);
  std::filesystem::remove(path);

  EXPECT_THROW(Writer("/nonexistent-dir/x.mcap"), Error);
  if (std::filesystem::exists("/dev/full")) {
    // A full disk: the error comes at the latest from Close(), and names the file.
    try {
      WriterOptions options;
      options.chunk_size_bytes = 1024;
      Writer full("/dev/full", options);
      const auto c = full.AddChannel(0, "t", "raw");
      const Bytes data(512);
      for (int i = 0; i < 64; ++i) full.WriteMessage(c, 0, 0, 0, data);
      full.Close();
      ADD_FAILURE() << "no error writing to /dev/full";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    }
  }
}

TEST(McapReader, TruncatedFilesGiveAPrefixAndTheStopOffset) {
  const std::string path = TempPath("full.mcap");
  const std::string cut_path = TempPath("cut.mcap");
  const auto sent = WriteSample(path, Compression::kZstd, 1500);
  const Bytes full = ReadFile(path);
  const Read whole = ReadAll(path);
  ASSERT_TRUE(whole.result.complete);
  ASSERT_GT(whole.chunk_offsets.size(), 3U);

  std::vector<std::size_t> cuts;
  for (std::size_t n = 0; n < full.size(); n += 53) cuts.push_back(n);
  for (std::size_t n = full.size() - 120; n < full.size(); ++n) cuts.push_back(n);
  for (const auto at : whole.chunk_offsets) {
    cuts.push_back(at);
    cuts.push_back(at + 1);
    cuts.push_back(at + 9);
  }
  for (const std::size_t n : cuts) {
    WriteFile(cut_path, Bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n)));
    const Read r = ReadAll(cut_path);
    SCOPED_TRACE("cut at " + std::to_string(n));
    EXPECT_FALSE(r.result.complete);
    EXPECT_LE(r.result.stop_offset, n);
    EXPECT_NE(r.result.reason.find("at byte " + std::to_string(r.result.stop_offset)),
              std::string::npos)
        << r.result.reason;
    ASSERT_LE(r.messages.size(), sent.size());
    EXPECT_TRUE(std::equal(r.messages.begin(), r.messages.end(), sent.begin()));
    // Every chunk that ends before the cut is read.
    std::size_t whole_chunks = 0;
    for (std::size_t k = 1; k < whole.chunk_offsets.size(); ++k) {
      if (whole.chunk_offsets[k] <= n) whole_chunks = k;
    }
    EXPECT_GE(r.result.chunks, whole_chunks);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(cut_path);
}

TEST(McapReader, FlippedByteInAChunkIsACrcErrorAtThatChunk) {
  for (const auto compression : {Compression::kNone, Compression::kZstd}) {
    const std::string path = TempPath("flip.mcap");
    WriteSample(path, compression, 3000);
    const Read whole = ReadAll(path);
    ASSERT_GT(whole.chunk_offsets.size(), 3U);
    const std::uint64_t bad_chunk = whole.chunk_offsets[2];
    Bytes bytes = ReadFile(path);
    bytes[bad_chunk + 80] ^= 0x10;  // In the records (they start 53 bytes in).
    WriteFile(path, bytes);

    const Read r = ReadAll(path);
    EXPECT_FALSE(r.result.complete);
    EXPECT_EQ(r.result.stop_offset, bad_chunk);
    EXPECT_EQ(r.result.chunks, 2U);
    EXPECT_NE(r.result.reason.find("chunk record"), std::string::npos) << r.result.reason;
    if (compression == Compression::kNone) {
      EXPECT_NE(r.result.reason.find("CRC"), std::string::npos) << r.result.reason;
    }
    // ThrowUnlessComplete gives an Error with the offset.
    try {
      ThrowUnlessComplete(r.result);
      ADD_FAILURE() << "no throw";
    } catch (const Error& e) {
      EXPECT_EQ(e.offset(), bad_chunk);
    }
    std::filesystem::remove(path);
  }
}

TEST(McapReader, FlippedByteOutsideChunksFailsTheDataOrSummaryCrc) {
  const std::string path = TempPath("flip2.mcap");
  WriteSample(path, Compression::kNone, 300);
  const Bytes good = ReadFile(path);

  // In the first channel record's metadata value "v" (data section, outside chunks).
  Bytes bytes = good;
  const std::string needle("\x01\x00\x00\x00v", 5);
  const auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(it, bytes.end());
  *(it + 4) = 'w';
  WriteFile(path, bytes);
  Read r = ReadAll(path);
  EXPECT_FALSE(r.result.complete);
  EXPECT_NE(r.result.reason.find("data section CRC"), std::string::npos) << r.result.reason;
  EXPECT_EQ(r.messages.size(), 300U);  // Every message was read before Data End.

  // In the summary: the last summary offset's group_length, just before the footer.
  bytes = good;
  bytes[bytes.size() - 8 - 29 - 5] ^= 0x01;
  WriteFile(path, bytes);
  r = ReadAll(path);
  EXPECT_FALSE(r.result.complete);
  EXPECT_NE(r.result.reason.find("CRC"), std::string::npos) << r.result.reason;

  // The trailing magic.
  bytes = good;
  bytes.back() ^= 0x01;
  WriteFile(path, bytes);
  r = ReadAll(path);
  EXPECT_FALSE(r.result.complete);
  EXPECT_NE(r.result.reason.find("trailing magic"), std::string::npos) << r.result.reason;
  std::filesystem::remove(path);
}

// A file built by hand: unknown and private records between the others, a message outside any
// chunk, no CRCs (0), no summary.
TEST(McapReader, UnknownOpcodesAreSkipped) {
  Bytes f(std::begin(kMagic), std::end(kMagic));
  auto record = [&](std::uint8_t op, const Bytes& body) {
    f.push_back(op);
    for (int i = 0; i < 8; ++i) f.push_back(static_cast<std::uint8_t>(body.size() >> (8 * i)));
    f.insert(f.end(), body.begin(), body.end());
  };
  auto str = [](const std::string& s) {
    Bytes b(4 + s.size(), 0);
    b[0] = static_cast<std::uint8_t>(s.size());
    std::copy(s.begin(), s.end(), b.begin() + 4);
    return b;
  };
  auto cat = [](std::initializer_list<Bytes> parts) {
    Bytes b;
    for (const auto& p : parts) b.insert(b.end(), p.begin(), p.end());
    return b;
  };
  record(0x01, cat({str(""), str("hand")}));
  record(0x42, {1, 2, 3});
  record(0x04, cat({{7, 0, 0, 0}, str("t"), str("raw"), {0, 0, 0, 0}}));
  record(0x81, {});
  record(0x05, cat({{7, 0}, {5, 0, 0, 0}, Bytes(8, 1), Bytes(8, 2), {0xAB, 0xCD}}));
  record(0x0F, {0, 0, 0, 0});
  record(0x02, Bytes(20, 0));
  f.insert(f.end(), std::begin(kMagic), std::end(kMagic));
  const std::string path = TempPath("hand.mcap");
  WriteFile(path, f);
  const Read r = ReadAll(path);
  EXPECT_TRUE(r.result.complete) << r.result.reason;
  EXPECT_EQ(r.result.skipped_records, 2U);
  ASSERT_EQ(r.messages.size(), 1U);
  EXPECT_EQ(r.messages[0].channel_id, 7U);
  EXPECT_EQ(r.messages[0].sequence, 5U);
  EXPECT_EQ(r.messages[0].data, (Bytes{0xAB, 0xCD}));

  // A record whose length runs past the end of the file.
  Bytes longer = f;
  const std::size_t unknown_at = 8 + 9 + 4 + 4 + 4;  // After the magic and the header record.
  for (int i = 0; i < 8; ++i) longer[unknown_at + 1 + i] = 0x7F;
  WriteFile(path, longer);
  const Read bad = ReadAll(path);
  EXPECT_FALSE(bad.result.complete);
  EXPECT_EQ(bad.result.stop_offset, unknown_at);
  EXPECT_NE(bad.result.reason.find("unknown 0x42 record"), std::string::npos) << bad.result.reason;
  EXPECT_NE(bad.result.reason.find("past the end"), std::string::npos) << bad.result.reason;
  std::filesystem::remove(path);
}

TEST(McapReader, NotAnMcapFile) {
  const std::string path = TempPath("not.mcap");
  WriteFile(path, Bytes{'h', 'e', 'l', 'l', 'o'});
  const Read r = ReadAll(path);
  EXPECT_FALSE(r.result.complete);
  EXPECT_EQ(r.result.stop_offset, 0U);
  EXPECT_NE(r.result.reason.find("magic"), std::string::npos);
  std::filesystem::remove(path);
  EXPECT_THROW(Reader("/nonexistent-dir/x.mcap"), Error);
}

TEST(McapCrc, MatchesZlib) {
  // zlib's crc32 of "123456789" (the standard check value).
  EXPECT_EQ(Crc32Update(0, AsBytes("123456789")), 0xCBF43926U);
  EXPECT_EQ(Crc32Update(Crc32Update(0, AsBytes("1234")), AsBytes("56789")), 0xCBF43926U);
}

TEST(McapCan, PayloadRoundTripAndCandumpText) {
  const CanFrame f{0x123, 3, {0xDE, 0xAD, 0xBE, 0, 0, 0, 0, 0}};
  const auto payload = EncodeCanFrame(f);
  EXPECT_EQ(payload[0], 0x23);
  EXPECT_EQ(payload[1], 0x01);
  EXPECT_EQ(payload[4], 3);
  const auto back = DecodeCanFrame(payload);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->can_id, 0x123U);
  EXPECT_EQ(back->dlc, 3);
  EXPECT_EQ(back->data[2], 0xBE);
  EXPECT_FALSE(DecodeCanFrame(std::span(payload).first(12)).has_value());

  EXPECT_EQ(CandumpLine(1'436'509'052'249'713'999ULL, "vcan0", f),
            "(1436509052.249713) vcan0 123#DEADBE");
  const CanFrame ext{kCanEffFlag | 0x1ABCDEF, 0, {}};
  EXPECT_EQ(CandumpLine(5'000'000'000ULL, "can1", ext), "(5.000000) can1 01ABCDEF#");
  const CanFrame rtr{kCanRtrFlag | 0x7FF, 2, {}};
  EXPECT_EQ(CandumpLine(0, "vcan0", rtr), "(0.000000) vcan0 7FF#R2");
}

}  // namespace
}  // namespace adcs::mcap
