// Checks a lockstep run's recording.mcap (deploy/hil run --record --monitor --csv-every = one
// control period) against the rig's own files: the file reads completely; every DDS channel's
// schema is the IDL text of its type; each per-step topic's count is at most the plant's control
// steps (= the CSV rows) and at least half (best-effort readers), the recorded seqs of the sensor
// sets and commands increase within the run's steps, the monitor received no more than the
// steps; the recorder dropped nothing from its queues; the first command decoded from its CDR
// bytes with the generated type carries the torque the CSV row of its step shows. Writes the expected counts for tests/mcap/outside/check.mjs.
// Usage: recording_check RUN_DIR IDL_DIR EXPECTED_JSON_OUT. Exit 0 when all holds, 1 otherwise.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "adcs/idl/cdr.h"
#include "adcs/idl/topics.h"
#include "adcs/mcap/reader.h"

namespace {

int failures = 0;

// One CDR message decoded with the generated type (a default sample when it does not decode).
template <typename PubSubT>
typename PubSubT::type Decode(std::span<const std::uint8_t> bytes) {
  return adcs::idl::FromCdr<PubSubT>(bytes).value_or(typename PubSubT::type{});
}
void Expect(bool ok, const std::string& what) {
  if (!ok) {
    std::cerr << "recording_check: " << what << "\n";
    ++failures;
  }
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// As monitor/recorder/CMakeLists.txt embeds it: the lines starting with '#' removed (kept empty).
std::string WithoutPreprocessor(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const bool last = end == std::string::npos;
    if (last) end = text.size();
    if (text[start] != '#') out.append(text, start, end - start);
    if (!last) out.push_back('\n');
    start = end + 1;
  }
  return out;
}

// The CSV's rows (header dropped), each split at commas.
std::vector<std::vector<std::string>> CsvRows(const std::string& path, std::vector<std::string>& header) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (first) {
      header = cells;
      first = false;
    } else {
      rows.push_back(cells);
    }
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: recording_check RUN_DIR IDL_DIR EXPECTED_JSON_OUT\n";
    return 2;
  }
  const std::string run = argv[1], idl_dir = argv[2];
  adcs::mcap::Reader reader(run + "/recording.mcap");
  std::map<std::uint16_t, std::uint64_t> counts;
  std::vector<std::uint8_t> first_command;
  std::uint16_t command_channel = 0xFFFF;
  // The seqs of the sensor sets and of the sets the commands answer, in file order.
  std::map<std::string, std::vector<std::uint64_t>> seqs;
  const adcs::mcap::ReadResult result = reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    ++counts[m.channel_id];
    const std::string& topic = reader.channels().at(m.channel_id).topic;
    if (topic == adcs::idl::kSensorSetTopic) {
      seqs[topic].push_back(Decode<adcs::msg::SensorSetPubSubType>(m.data).stamp().seq());
    } else if (topic == adcs::idl::kWheelTorqueCommandTopic) {
      seqs[topic].push_back(
          Decode<adcs::msg::WheelTorqueCommandPubSubType>(m.data).answers().seq());
    }
  });
  Expect(result.complete, "the file does not read completely: " + result.reason);
  std::map<std::string, std::uint64_t> by_topic;
  for (const auto& [id, c] : reader.channels()) by_topic[c.topic] = counts[id];
  // The first pass learns the channel ids; a second one finds the first command.
  for (const auto& [id, c] : reader.channels()) {
    if (c.topic == adcs::idl::kWheelTorqueCommandTopic) command_channel = id;
  }
  reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    if (m.channel_id == command_channel && first_command.empty()) {
      first_command.assign(m.data.begin(), m.data.end());
    }
  });

  // Schemas: the IDL texts, stamp.idl's first.
  const std::map<std::string, std::string> file_of{
      {"adcs::msg::Attitude", "attitude"}, {"adcs::msg::BodyRate", "body_rate"},
      {"adcs::msg::SensorSet", "sensor_set"}, {"adcs::msg::WheelTelemetry", "wheel_telemetry"},
      {"adcs::msg::WheelTorqueCommand", "wheel_torque_command"},
      {"adcs::msg::LoopTiming", "loop_timing"}, {"adcs::msg::CommandReceipt", "command_receipt"}};
  const std::string stamp = WithoutPreprocessor(ReadText(idl_dir + "/stamp.idl"));
  int idl_schemas = 0;
  for (const auto& [id, s] : reader.schemas()) {
    Expect(s.encoding == "omgidl", s.name + ": schema encoding " + s.encoding);
    const auto f = file_of.find(s.name);
    if (f == file_of.end()) continue;
    const std::string want = stamp + WithoutPreprocessor(ReadText(idl_dir + "/" + f->second + ".idl"));
    Expect(std::string(s.data.begin(), s.data.end()) == want, s.name + ": schema is not the IDL text");
    ++idl_schemas;
  }
  Expect(idl_schemas == static_cast<int>(file_of.size()),
         "IDL schemas: " + std::to_string(idl_schemas) + " of " + std::to_string(file_of.size()));
  for (const auto& [id, c] : reader.channels()) {
    Expect(c.message_encoding == "cdr", c.topic + ": message encoding " + c.message_encoding);
    Expect(c.metadata.count("topic") && c.metadata.count("satellite") &&
               (c.topic == "adcs/recorder/clock" || c.metadata.count("qos_profile")),
           c.topic + ": channel metadata without topic, qos_profile or satellite");
  }

  // Counts against the plant, the CSV and the monitor.
  const auto plant = nlohmann::json::parse(ReadText(run + "/plant_stats.json"));
  const auto monitor = nlohmann::json::parse(ReadText(run + "/monitor/monitor_summary.json"));
  const std::uint64_t steps = plant.at("control_steps").get<std::uint64_t>();
  std::vector<std::string> header;
  const auto rows = CsvRows(run + "/trajectory.csv", header);
  // The recorder's and the monitor's readers are best effort: a sample lost on the way (a full
  // socket buffer on a loaded host) is gone, by design (the rig is never held back). So each
  // count is at most the sender's (the plant's steps: one sample per topic per step; the CSV has
  // one row per step) and at least half of it, and the recorded seqs are each step's at most
  // once, in order (nothing invented, duplicated or reordered).
  const auto expect_count = [&](const char* topic, std::uint64_t sent, const std::string& whose) {
    const std::uint64_t n = by_topic[topic];
    Expect(n <= sent && 2 * n >= sent, std::string(topic) + ": " + std::to_string(n) +
                                           " messages, " + whose + " " + std::to_string(sent));
    if (n < sent) std::cout << "  " << topic << ": " << sent - n << " lost on the way (best effort)\n";
  };
  Expect(steps > 0, "the plant made no control steps");
  Expect(rows.size() == steps, "trajectory.csv rows " + std::to_string(rows.size()) +
                                   ", plant control_steps " + std::to_string(steps));
  for (const char* topic : {adcs::idl::kSensorSetTopic, adcs::idl::kWheelTorqueCommandTopic,
                            adcs::idl::kAttitudeTopic, adcs::idl::kBodyRateTopic,
                            adcs::idl::kWheelTelemetryTopic}) {
    expect_count(topic, steps, "plant control_steps");
  }
  for (const auto& [topic, s] : seqs) {
    bool ordered = true;
    for (std::size_t i = 0; i < s.size(); ++i) {
      ordered = ordered && s[i] >= 1 && s[i] <= steps && (i == 0 || s[i] > s[i - 1]);
    }
    Expect(ordered, topic + ": recorded seqs not increasing within 1.." + std::to_string(steps));
  }
  // The monitor, another best-effort observer, saw no more than the senders sent.
  const auto& topics = monitor.at("topics");
  for (const char* name : {"attitude", "body_rate", "torque_cmd", "wheel_tlm"}) {
    const auto received = topics.at(name).at("received").get<std::uint64_t>();
    Expect(received <= steps, std::string("monitor: ") + name + " received " +
                                  std::to_string(received) + " of " + std::to_string(steps));
  }

  // The recorder's metadata: nothing dropped, its written counts are the file's.
  const adcs::mcap::Metadata* meta = nullptr;
  for (const auto& m : reader.metadata()) {
    if (m.name == "adcs.recorder") meta = &m;
  }
  Expect(meta != nullptr, "no adcs.recorder metadata record");
  if (meta != nullptr) {
    Expect(meta->metadata.count("queue_capacity") == 1, "metadata: no queue_capacity");
    for (const auto& [topic, n] : by_topic) {
      if (topic == "adcs/recorder/clock") continue;
      const auto d = meta->metadata.find(topic + ".dropped");
      const auto w = meta->metadata.find(topic + ".written");
      Expect(d != meta->metadata.end() && d->second == "0", topic + ": dropped not 0");
      Expect(w != meta->metadata.end() && w->second == std::to_string(n), topic + ": written != file's count");
    }
  }

  // The first command's CDR, decoded with the generated type, is the CSV's commanded torque at
  // the step that answers it (row k = sensor seq k + 1; the plant applies it over step k).
  Expect(!first_command.empty(), "no command message");
  if (!first_command.empty()) {
    const adcs::msg::WheelTorqueCommand cmd =
        Decode<adcs::msg::WheelTorqueCommandPubSubType>(first_command);
    Expect(cmd.answers().seq() >= 1, "the first command's CDR does not deserialize");
    const std::uint64_t k = cmd.answers().seq() - 1;
    std::size_t col = 0;
    while (col < header.size() && header[col] != "tw_cmd_x_nm") ++col;
    Expect(k < rows.size() && col + 2 < header.size(), "no CSV row for the first command");
    if (k < rows.size() && col + 2 < header.size()) {
      for (int axis = 0; axis < 3; ++axis) {
        const double csv = std::stod(rows[k][col + axis]);
        const double recorded = cmd.wheel_torque_cmd_nm()[axis];
        // The CSV prints 9 significant digits.
        Expect(std::abs(csv - recorded) <= 1e-8 * std::max(1.0, std::abs(recorded)),
               "axis " + std::to_string(axis) + ": recorded torque " + std::to_string(recorded) +
                   ", CSV row " + std::to_string(k) + " " + rows[k][col + axis]);
      }
      std::cout << "recording_check: first command answers seq " << cmd.answers().seq()
                << ", torque x " << cmd.wheel_torque_cmd_nm()[0] << " N m, CSV "
                << rows[k][col] << "\n";
    }
  }

  // What check.mjs expects (the counts just checked against the rig).
  nlohmann::json expected;
  const auto& stats = reader.statistics();
  Expect(stats.has_value(), "no statistics record");
  if (stats) {
    expected["messageCount"] = stats->message_count;
    expected["chunkCount"] = stats->chunk_count;
    expected["metadataCount"] = stats->metadata_count;
    expected["messageStartTime"] = std::to_string(stats->message_start_time_ns);
    expected["messageEndTime"] = std::to_string(stats->message_end_time_ns);
  }
  expected["compression"] = "zstd";
  expected["channels"] = nlohmann::json::object();
  for (const auto& [topic, n] : by_topic) expected["channels"][topic] = n;
  expected["schemas"] = nlohmann::json::array();
  for (const auto& [id, s] : reader.schemas()) {
    expected["schemas"].push_back({{"name", s.name}, {"encoding", s.encoding}});
  }
  std::ofstream(argv[3]) << expected.dump(2) << "\n";

  for (const auto& [topic, n] : by_topic) std::cout << "  " << topic << ": " << n << "\n";
  if (failures > 0) return 1;
  std::cout << "recording_check: " << run << ": complete, IDL schemas, counts within the plant's "
            << "steps, seqs in order, no drops, command CDR = CSV torque\n";
  return 0;
}
