// ReadRecording and Compare (plant_sim/replay/recording.h) on synthetic recordings: the CDR bytes
// the rig's types serialize to, in a file written by adcs_mcap as the recorder writes it.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "adcs/idl/cdr.h"
#include "adcs/idl/names.h"
#include "adcs/mcap/writer.h"
#include "recording.h"

namespace adcs::replay {
namespace {

namespace fs = std::filesystem;

template <typename PubSubT>
std::vector<std::uint8_t> Cdr(const typename PubSubT::type& sample) {
  std::vector<std::uint8_t> bytes = idl::ToCdr<PubSubT>(sample);
  EXPECT_FALSE(bytes.empty());
  return bytes;
}

std::span<const std::uint8_t> Bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

adcs::msg::SensorSet Set(std::uint32_t satellite, std::uint64_t seq) {
  adcs::msg::SensorSet s;
  s.satellite_id(satellite);
  s.stamp().seq(seq);
  s.sim_time_s(0.01 * static_cast<double>(seq - 1));
  s.q_IB({0.0, 0.0, 0.0, 1.0});
  return s;
}

adcs::msg::WheelTorqueCommand Command(std::uint32_t satellite, std::uint64_t seq) {
  adcs::msg::WheelTorqueCommand c;
  c.satellite_id(satellite);
  c.stamp().seq(seq);
  c.answers().seq(seq);
  c.wheel_torque_cmd_nm({0.001 * static_cast<double>(seq), -0.5, 0.25});
  return c;
}

struct FileSpec {
  std::uint32_t satellite{1};
  int steps{200};
  std::string set_schema{"adcs::msg::SensorSet"};
};

// A recording as the recorder writes it: one schema per type (the IDL text), one channel per
// topic, CDR messages; small chunks so that a damaged file has a readable prefix.
std::string WriteRecording(const std::string& name, const FileSpec& spec) {
  const std::string path = (fs::temp_directory_path() / ("adcs_replay_" + name + ".mcap")).string();
  mcap::WriterOptions options;
  options.chunk_size_bytes = 4096;
  mcap::Writer w(path, options);
  const auto set_schema = w.AddSchema(spec.set_schema, "omgidl", Bytes("struct SensorSet {};"));
  const auto cmd_schema =
      w.AddSchema("adcs::msg::WheelTorqueCommand", "omgidl", Bytes("struct WheelTorqueCommand {};"));
  const auto sets = w.AddChannel(set_schema, idl::kSensorSetTopic, "cdr", {{"topic", idl::kSensorSetTopic}});
  const auto cmds = w.AddChannel(cmd_schema, idl::kWheelTorqueCommandTopic, "cdr", {});
  for (int k = 1; k <= spec.steps; ++k) {
    const auto t = static_cast<std::uint64_t>(k) * 1000;
    w.WriteMessage(sets, k, t, t, Cdr<adcs::msg::SensorSetPubSubType>(Set(spec.satellite, k)));
    w.WriteMessage(cmds, k, t + 1, t + 1,
                   Cdr<adcs::msg::WheelTorqueCommandPubSubType>(Command(spec.satellite, k)));
  }
  w.Close();
  return path;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::vector<ReplayedStep> Echo(const Recording& r) {
  std::vector<ReplayedStep> steps;
  for (const auto& s : r.sensor_sets) {
    steps.push_back({s.stamp().seq(), s.sim_time_s(), r.commands.at(s.stamp().seq())});
  }
  return steps;
}

TEST(ReplayRecordingTest, SetsInOrderAndCommandsByTheSeqTheyAnswer) {
  const Recording r = ReadRecording(WriteRecording("good", {}), 1);
  EXPECT_TRUE(r.complete) << r.damage;
  ASSERT_EQ(r.sensor_sets.size(), 200u);
  ASSERT_EQ(r.commands.size(), 200u);
  for (std::size_t i = 0; i < r.sensor_sets.size(); ++i) {
    EXPECT_EQ(r.sensor_sets[i].stamp().seq(), i + 1);
  }
  EXPECT_EQ(r.commands.at(7).wheel_torque_cmd_nm()[0], 0.007);
  EXPECT_EQ(r.other_satellites, 0u);
}

TEST(ReplayRecordingTest, IdenticalCommandsCompareIdenticalAndOneChangedBitIsTheFirstDivergence) {
  const Recording r = ReadRecording(WriteRecording("compare", {}), 1);
  std::vector<ReplayedStep> steps = Echo(r);
  Comparison same = Compare(r, steps);
  EXPECT_FALSE(same.first.has_value());
  EXPECT_EQ(same.compared, 200u);
  EXPECT_EQ(same.max_abs_difference_nm, 0.0);

  steps[49].command.wheel_torque_cmd_nm()[2] = std::nextafter(0.25, 1.0);  // seq 50, axis z
  steps[120].command.wheel_torque_cmd_nm()[0] += 0.5;                      // seq 121, axis x
  steps[150].command.safe_mode(true);                                      // seq 151
  const Comparison c = Compare(r, steps);
  ASSERT_TRUE(c.first.has_value());
  EXPECT_EQ(c.first->seq, 50u);
  EXPECT_EQ(c.first->axis, 2);
  EXPECT_DOUBLE_EQ(c.first->sim_time_s, 0.49);
  EXPECT_EQ(c.first->recorded, 0.25);
  EXPECT_DOUBLE_EQ(c.max_abs_difference_nm, 0.5);
  EXPECT_EQ(c.differing_steps, 3u);
}

TEST(ReplayRecordingTest, ATruncatedFileGivesItsPrefixAndSaysWhere) {
  const std::string good = ReadAll(WriteRecording("truncate_src", {}));
  const std::string path = (fs::temp_directory_path() / "adcs_replay_truncated.mcap").string();
  WriteAll(path, good.substr(0, good.size() / 2));
  const Recording r = ReadRecording(path, 1);
  EXPECT_FALSE(r.complete);
  EXPECT_NE(r.damage.find("at byte"), std::string::npos) << r.damage;
  EXPECT_GT(r.sensor_sets.size(), 10u);
  EXPECT_LT(r.sensor_sets.size(), 200u);
  for (std::size_t i = 0; i < r.sensor_sets.size(); ++i) {
    EXPECT_EQ(r.sensor_sets[i].stamp().seq(), i + 1);  // the prefix, in order, nothing skipped
  }
}

TEST(ReplayRecordingTest, ABadCrcIsReportedWithItsOffset) {
  std::string bytes = ReadAll(WriteRecording("crc_src", {}));
  bytes[bytes.size() / 3] ^= 0x40;  // inside a chunk's compressed records
  const std::string path = (fs::temp_directory_path() / "adcs_replay_crc.mcap").string();
  WriteAll(path, bytes);
  const Recording r = ReadRecording(path, 1);
  EXPECT_FALSE(r.complete);
  EXPECT_NE(r.damage.find("at byte"), std::string::npos) << r.damage;
  EXPECT_LT(r.sensor_sets.size(), 200u);
}

TEST(ReplayRecordingTest, AnUnknownSchemaIsRefusedNamingTheChannel) {
  FileSpec spec;
  spec.set_schema = "acme::Pose";
  try {
    ReadRecording(WriteRecording("schema", spec), 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'adcs/sensor_set' has schema 'acme::Pose'"), std::string::npos)
        << e.what();
  }
}

TEST(ReplayRecordingTest, ARecordingOfAnotherSatelliteIsRefusedNamingItsSatellites) {
  FileSpec spec;
  spec.satellite = 2;
  try {
    ReadRecording(WriteRecording("other", spec), 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no sensor set of satellite 1 (the recording has satellite(s) 2)"),
              std::string::npos) << e.what();
  }
}

TEST(ReplayRecordingTest, NotAnMcapFileIsRefusedNamingIt) {
  const std::string path = (fs::temp_directory_path() / "adcs_replay_text.mcap").string();
  WriteAll(path, "satellite_id,q_x\n1,0\n");
  try {
    ReadRecording(path, 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adcs::replay
