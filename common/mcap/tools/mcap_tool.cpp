// mcap_tool: looks into MCAP files (common/mcap/README.md).
//   mcap_tool info FILE                      channels, schemas, counts, time range, where it stops
//   mcap_tool verify FILE                    exit 0 only when the file is whole and every CRC checks
//   mcap_tool candump FILE --channel TOPIC   a CAN channel as candump -L text
//   mcap_tool selftest-write FILE [--compression zstd|none] [--expected JSON]
//                                            a fixed test file (and what a reader must find in it)
//   mcap_tool rewrite FILE --out FILE [--compression zstd|none] [--chunk-bytes N]
//                                            FILE's records again, the writer timed
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "adcs/mcap/can_frame.h"
#include "adcs/mcap/reader.h"
#include "adcs/mcap/writer.h"

namespace {

using adcs::mcap::Reader;
using adcs::mcap::ReadResult;

constexpr int kUsage = 2;

int Usage() {
  std::fprintf(stderr,
               "usage: mcap_tool info FILE\n"
               "       mcap_tool verify FILE\n"
               "       mcap_tool candump FILE --channel TOPIC\n"
               "       mcap_tool selftest-write FILE [--compression zstd|none] [--expected JSON]\n"
               "       mcap_tool rewrite FILE --out FILE [--compression zstd|none] [--chunk-bytes N]\n");
  return kUsage;
}

struct Counts {
  std::map<std::uint16_t, std::uint64_t> per_channel;
  std::uint64_t start_ns{0}, end_ns{0}, total{0};
};

ReadResult CountAll(Reader& reader, Counts& counts) {
  return reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    if (counts.total == 0) counts.start_ns = counts.end_ns = m.log_time_ns;
    counts.start_ns = std::min(counts.start_ns, m.log_time_ns);
    counts.end_ns = std::max(counts.end_ns, m.log_time_ns);
    ++counts.total;
    ++counts.per_channel[m.channel_id];
  });
}

// Empty when the summary statistics agree with what was read.
std::string StatisticsMismatch(const Reader& reader, const Counts& counts) {
  if (!reader.statistics()) return "";
  const auto& s = *reader.statistics();
  std::map<std::uint16_t, std::uint64_t> stated;
  for (const auto& [id, n] : s.channel_message_counts) {
    if (n != 0) stated[id] = n;
  }
  if (s.message_count != counts.total) {
    return "statistics say " + std::to_string(s.message_count) + " messages, the file has " +
           std::to_string(counts.total);
  }
  if (!s.channel_message_counts.empty() && stated != counts.per_channel) {
    return "statistics' per-channel counts differ from the messages in the file";
  }
  return "";
}

int Info(const std::string& path) {
  Reader reader(path);
  Counts counts;
  const ReadResult r = CountAll(reader, counts);
  std::printf("file: %s (%llu bytes)\n", path.c_str(),
              static_cast<unsigned long long>(reader.file_size()));
  std::printf("status: %s\n", r.complete ? "complete" : ("stops " + r.reason).c_str());
  std::printf("messages: %llu in %llu chunks (%llu records skipped)\n",
              static_cast<unsigned long long>(r.messages),
              static_cast<unsigned long long>(r.chunks),
              static_cast<unsigned long long>(r.skipped_records));
  if (counts.total > 0) {
    std::printf("log time: %llu .. %llu ns (%.3f s)\n",
                static_cast<unsigned long long>(counts.start_ns),
                static_cast<unsigned long long>(counts.end_ns),
                static_cast<double>(counts.end_ns - counts.start_ns) * 1e-9);
  }
  std::printf("schemas: %zu\n", reader.schemas().size());
  for (const auto& [id, s] : reader.schemas()) {
    std::printf("  %u %s [%s] %zu bytes\n", id, s.name.c_str(), s.encoding.c_str(), s.data.size());
  }
  std::printf("channels: %zu\n", reader.channels().size());
  for (const auto& [id, c] : reader.channels()) {
    const auto it = counts.per_channel.find(id);
    std::printf("  %u %s [%s] schema %u: %llu messages\n", id, c.topic.c_str(),
                c.message_encoding.c_str(), c.schema_id,
                static_cast<unsigned long long>(it == counts.per_channel.end() ? 0 : it->second));
  }
  std::printf("metadata: %zu\n", reader.metadata().size());
  for (const auto& m : reader.metadata()) {
    std::printf("  %s (%zu keys)\n", m.name.c_str(), m.metadata.size());
  }
  if (reader.statistics()) {
    const std::string mismatch = StatisticsMismatch(reader, counts);
    std::printf("statistics: %s\n", mismatch.empty() ? "agree with the messages" : mismatch.c_str());
  } else {
    std::printf("statistics: none read\n");
  }
  return 0;
}

int Verify(const std::string& path) {
  Reader reader(path);
  Counts counts;
  const ReadResult r = CountAll(reader, counts);
  if (!r.complete) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), r.reason.c_str());
    return 1;
  }
  const std::string mismatch = StatisticsMismatch(reader, counts);
  if (!mismatch.empty()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), mismatch.c_str());
    return 1;
  }
  std::printf("%s: ok, %llu messages in %llu chunks, every CRC checks\n", path.c_str(),
              static_cast<unsigned long long>(r.messages),
              static_cast<unsigned long long>(r.chunks));
  return 0;
}

int Candump(const std::string& path, const std::string& topic) {
  Reader reader(path);
  std::uint64_t bad = 0;
  std::uint64_t printed = 0;
  bool found = false;
  const ReadResult r = reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    const auto& channel = reader.channels().at(m.channel_id);
    if (channel.topic != topic) return;
    found = true;
    const auto frame = adcs::mcap::DecodeCanFrame(m.data);
    if (!frame || channel.message_encoding != adcs::mcap::kCanMessageEncoding) {
      ++bad;
      return;
    }
    const auto ifname = channel.metadata.find(adcs::mcap::kCanIfnameKey);
    const std::string line = adcs::mcap::CandumpLine(
        m.log_time_ns, ifname == channel.metadata.end() ? "can" : ifname->second, *frame);
    std::printf("%s\n", line.c_str());
    ++printed;
  });
  int rc = 0;
  if (!found) {
    bool known = false;
    for (const auto& [id, c] : reader.channels()) known = known || c.topic == topic;
    if (!known) {
      std::fprintf(stderr, "%s: no channel %s\n", path.c_str(), topic.c_str());
      rc = 1;
    }
  }
  if (bad > 0) {
    std::fprintf(stderr, "%s: %llu messages on %s are not %s payloads (13 bytes, dlc <= 8)\n",
                 path.c_str(), static_cast<unsigned long long>(bad), topic.c_str(),
                 adcs::mcap::kCanMessageEncoding);
    rc = 1;
  }
  if (!r.complete) {
    std::fprintf(stderr, "%s: %llu frames printed; reading stopped %s\n", path.c_str(),
                 static_cast<unsigned long long>(printed), r.reason.c_str());
    rc = 1;
  }
  return rc;
}

// A fixed file: two schema'd channels, one CAN channel, 6000 messages over several chunks, one
// metadata record. The expected JSON is what tests/mcap/outside/check.mjs compares.
int SelftestWrite(const std::string& path, const std::string& compression,
                  const std::string& expected_path) {
  adcs::mcap::WriterOptions options;
  options.chunk_size_bytes = 32 * 1024;  // run_check.sh's rewrite passes the same
  if (compression == "none") {
    options.compression = adcs::mcap::Compression::kNone;
  } else if (compression != "zstd") {
    std::fprintf(stderr, "mcap_tool: --compression is zstd or none, not %s\n", compression.c_str());
    return kUsage;
  }
  adcs::mcap::Writer writer(path, options);
  const std::string idl_state = "struct RigState { double t_s; double q_IB[4]; };";
  const std::string idl_cmd = "struct WheelCmd { double torque_nm[4]; };";
  const auto s_state = writer.AddSchema(
      "adcs::RigState", "ros2idl",
      {reinterpret_cast<const std::uint8_t*>(idl_state.data()), idl_state.size()});
  const auto s_cmd = writer.AddSchema(
      "adcs::WheelCmd", "ros2idl",
      {reinterpret_cast<const std::uint8_t*>(idl_cmd.data()), idl_cmd.size()});
  const auto c_state = writer.AddChannel(s_state, "rig/state", "cdr", {{"qos", "reliable"}});
  const auto c_cmd = writer.AddChannel(s_cmd, "rig/wheel_cmd", "cdr");
  const auto c_can = writer.AddChannel(0, "can/vcan0", adcs::mcap::kCanMessageEncoding,
                                       {{adcs::mcap::kCanIfnameKey, "vcan0"}});
  writer.AddMetadata("run", {{"scenario", "selftest"}, {"commit", "none"}});
  std::vector<std::uint8_t> payload(40);
  std::map<std::string, std::uint64_t> counts;
  const std::uint64_t t0_ns = 1'700'000'000'000'000'000ULL;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const std::uint64_t t_ns = t0_ns + std::uint64_t{i} * 1'000'000ULL;
    for (std::size_t k = 0; k < payload.size(); ++k) payload[k] = static_cast<std::uint8_t>(i + k);
    writer.WriteMessage(c_state, i, t_ns, t_ns, payload);
    ++counts["rig/state"];
    if (i % 2 == 0) {
      writer.WriteMessage(c_cmd, i / 2, t_ns + 100, t_ns + 100,
                          std::span<const std::uint8_t>(payload).first(32));
      ++counts["rig/wheel_cmd"];
    }
    if (i % 3 == 0) {
      adcs::mcap::CanFrame f{0x123U + (i % 4), 8, {}};
      for (std::size_t k = 0; k < 8; ++k) f.data[k] = static_cast<std::uint8_t>(i >> k);
      writer.WriteMessage(c_can, i / 3, t_ns + 200, t_ns + 200, adcs::mcap::EncodeCanFrame(f));
      ++counts["can/vcan0"];
    }
  }
  writer.Close();
  const auto& s = writer.statistics();
  if (!expected_path.empty()) {
    std::ofstream out(expected_path);
    out << "{\n  \"compression\": \"" << (compression == "none" ? "" : "zstd") << "\",\n"
        << "  \"messageCount\": " << s.message_count << ",\n"
        << "  \"chunkCount\": " << s.chunk_count << ",\n"
        << "  \"metadataCount\": " << s.metadata_count << ",\n"
        << "  \"messageStartTime\": \"" << s.message_start_time_ns << "\",\n"
        << "  \"messageEndTime\": \"" << s.message_end_time_ns << "\",\n"
        << "  \"schemas\": [{\"name\": \"adcs::RigState\", \"encoding\": \"ros2idl\"}, "
        << "{\"name\": \"adcs::WheelCmd\", \"encoding\": \"ros2idl\"}],\n"
        << "  \"channels\": {";
    bool first = true;
    for (const auto& [topic, n] : counts) {
      out << (first ? "" : ", ") << "\"" << topic << "\": " << n;
      first = false;
    }
    out << "}\n}\n";
    if (!out) {
      std::fprintf(stderr, "mcap_tool: cannot write %s\n", expected_path.c_str());
      return 1;
    }
  }
  std::printf("%s: %llu messages in %u chunks\n", path.c_str(),
              static_cast<unsigned long long>(s.message_count), s.chunk_count);
  return 0;
}

// Writes FILE's schemas, channels, messages and metadata into OUT with `compression`, timing the
// writer alone (the messages are read into memory first): what compression costs and saves on
// a real recording (deploy/bench/record.sh).
int Rewrite(const std::string& path, const std::string& out_path, const std::string& compression,
            const std::string& chunk_bytes) {
  if (compression != "zstd" && compression != "none") return Usage();
  char* end = nullptr;
  const unsigned long long chunk = std::strtoull(chunk_bytes.c_str(), &end, 10);
  if (end == chunk_bytes.c_str() || *end != '\0' || chunk == 0) return Usage();
  Reader reader(path);
  struct Message {
    std::uint16_t channel_id;
    std::uint32_t sequence;
    std::uint64_t log_time_ns, publish_time_ns;
    std::vector<std::uint8_t> data;
  };
  std::vector<Message> messages;
  std::uint64_t payload_bytes = 0;
  const ReadResult r = reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    messages.push_back({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns,
                        {m.data.begin(), m.data.end()}});
    payload_bytes += m.data.size();
  });
  adcs::mcap::ThrowUnlessComplete(r);
  adcs::mcap::WriterOptions options;
  options.compression = compression == "none" ? adcs::mcap::Compression::kNone : adcs::mcap::Compression::kZstd;
  options.chunk_size_bytes = chunk;
  const auto start = std::chrono::steady_clock::now();
  adcs::mcap::Writer writer(out_path, options);
  std::map<std::uint16_t, std::uint16_t> schema_of, channel_of;
  for (const auto& [id, schema] : reader.schemas()) {
    schema_of[id] = writer.AddSchema(schema.name, schema.encoding, schema.data);
  }
  for (const auto& [id, channel] : reader.channels()) {
    channel_of[id] = writer.AddChannel(channel.schema_id == 0 ? 0 : schema_of.at(channel.schema_id),
                                       channel.topic, channel.message_encoding, channel.metadata);
  }
  for (const Message& m : messages) {
    writer.WriteMessage(channel_of.at(m.channel_id), m.sequence, m.log_time_ns, m.publish_time_ns,
                        m.data);
  }
  for (const adcs::mcap::Metadata& m : reader.metadata()) writer.AddMetadata(m.name, m.metadata);
  writer.Close();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto out_bytes = std::filesystem::file_size(out_path);
  std::printf("rewrite: %s: %zu messages, %llu payload bytes, compression %s: %llu bytes in %.3f s "
              "(%.0f ns per message)\n",
              out_path.c_str(), messages.size(), static_cast<unsigned long long>(payload_bytes),
              compression.c_str(), static_cast<unsigned long long>(out_bytes), seconds,
              messages.empty() ? 0.0 : seconds * 1e9 / static_cast<double>(messages.size()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return Usage();
  const std::string command = argv[1];
  const std::string path = argv[2];
  std::map<std::string, std::string> options;
  for (int i = 3; i < argc; ++i) {
    const std::string key = argv[i];
    if (key.rfind("--", 0) != 0 || i + 1 >= argc) return Usage();
    options[key] = argv[++i];
  }
  auto option = [&](const std::string& key, const std::string& fallback) {
    const auto it = options.find(key);
    return it == options.end() ? fallback : it->second;
  };
  try {
    if (command == "info") return Info(path);
    if (command == "verify") return Verify(path);
    if (command == "candump") {
      if (options.count("--channel") == 0) return Usage();
      return Candump(path, options["--channel"]);
    }
    if (command == "rewrite") {
      if (options.count("--out") == 0) return Usage();
      return Rewrite(path, options["--out"], option("--compression", "zstd"),
                     option("--chunk-bytes", std::to_string(adcs::mcap::WriterOptions{}.chunk_size_bytes)));
    }
    if (command == "selftest-write") {
      return SelftestWrite(path, option("--compression", "zstd"), option("--expected", ""));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcap_tool: %s\n", e.what());
    return 1;
  }
  return Usage();
}
