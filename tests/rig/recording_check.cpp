// Checks a lockstep run's recording.mcap (deploy/hil run --record --monitor --csv-every = one
// control period) against the rig's own files: the file reads completely; every DDS channel's
// schema is the IDL text of its type; the sensor_set, attitude and command counts equal the
// plant's control steps and the CSV rows; the sensor topics' counts equal the monitor's
// received counts (and the commands' are at least its); the recorder dropped
// nothing; the first command decoded from its CDR bytes with the generated type carries the
// torque the CSV row of its step shows. Writes the expected counts for tests/mcap/outside/check.mjs.
// Usage: recording_check RUN_DIR IDL_DIR EXPECTED_JSON_OUT. Exit 0 when all holds, 1 otherwise.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "adcs/idl/topics.h"
#include "adcs/mcap/reader.h"

namespace {

int failures = 0;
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
  const adcs::mcap::ReadResult result = reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    ++counts[m.channel_id];
    if (m.channel_id == command_channel && first_command.empty()) {
      first_command.assign(m.data.begin(), m.data.end());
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
  const auto expect_count = [&](const char* topic, std::uint64_t want, const std::string& whose) {
    Expect(by_topic[topic] == want, std::string(topic) + ": " + std::to_string(by_topic[topic]) +
                                        " messages, " + whose + " " + std::to_string(want));
  };
  Expect(steps > 0, "the plant made no control steps");
  expect_count(adcs::idl::kSensorSetTopic, steps, "plant control_steps");
  expect_count(adcs::idl::kWheelTorqueCommandTopic, steps, "plant control_steps");
  expect_count(adcs::idl::kSensorSetTopic, rows.size(), "trajectory.csv rows");
  const auto& topics = monitor.at("topics");
  expect_count(adcs::idl::kAttitudeTopic, topics.at("attitude").at("received").get<std::uint64_t>(), "monitor received");
  expect_count(adcs::idl::kBodyRateTopic, topics.at("body_rate").at("received").get<std::uint64_t>(), "monitor received");
  // The commands: the launcher lets the plant start once the recorder matched the controller's
  // command writer; the monitor may match it a few steps late, so it may have fewer.
  const auto monitor_commands = topics.at("torque_cmd").at("received").get<std::uint64_t>();
  Expect(monitor_commands <= by_topic[adcs::idl::kWheelTorqueCommandTopic],
         "the monitor received more commands (" + std::to_string(monitor_commands) + ") than recorded");
  expect_count(adcs::idl::kWheelTelemetryTopic, topics.at("wheel_tlm").at("received").get<std::uint64_t>(), "monitor received");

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
    adcs::msg::WheelTorqueCommandPubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(first_command.size()));
    std::memcpy(payload.data, first_command.data(), first_command.size());
    payload.length = static_cast<std::uint32_t>(first_command.size());
    adcs::msg::WheelTorqueCommand cmd;
    Expect(type.deserialize(&payload, &cmd), "the first command's CDR does not deserialize");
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
  std::cout << "recording_check: " << run << ": complete, IDL schemas, counts = plant steps = CSV "
            << "rows = monitor's, no drops, command CDR = CSV torque\n";
  return 0;
}
