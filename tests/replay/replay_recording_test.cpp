// ReadRecording and Compare, ReadRealtimeRecording, SendOffsetsNs and CompareRealtime
// (plant_sim/replay/recording.h) on synthetic recordings: the CDR bytes the rig's types
// serialize to, in a file written by adcs_mcap as the recorder writes it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <variant>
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
  c.rate_seq(seq);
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

// ---- Realtime ----

// A realtime recording as the recorder writes it: attitude, body rate and wheel telemetry of one
// instant every 10 ms (publish times in the plant's write order: wheels, rate, attitude, 2 us
// apart), written to the file in another order (the recorder's receive order: attitude first),
// and the controller's commands. `answers` lists the attitude seq each command answers, in the
// order they were sent (0: before the first sample).
std::string WriteRealtimeRecording(const std::string& name, std::uint32_t satellite,
                                   const std::vector<std::uint64_t>& answers) {
  const std::string path = (fs::temp_directory_path() / ("adcs_replay_rt_" + name + ".mcap")).string();
  mcap::Writer w(path, {});
  const auto schema = [&](const char* type) { return w.AddSchema(type, "omgidl", Bytes("struct X {};")); };
  const auto att = w.AddChannel(schema("adcs::msg::Attitude"), idl::kAttitudeTopic, "cdr", {});
  const auto rate = w.AddChannel(schema("adcs::msg::BodyRate"), idl::kBodyRateTopic, "cdr", {});
  const auto wheels = w.AddChannel(schema("adcs::msg::WheelTelemetry"), idl::kWheelTelemetryTopic, "cdr", {});
  const auto cmds = w.AddChannel(schema("adcs::msg::WheelTorqueCommand"), idl::kWheelTorqueCommandTopic, "cdr", {});
  constexpr std::uint64_t kT0 = 1'800'000'000'000'000'000;
  for (std::uint64_t k = 1; k <= 50; ++k) {
    const std::uint64_t t = kT0 + k * 10'000'000;
    adcs::msg::Attitude a;
    a.satellite_id(satellite);
    a.stamp().seq(k);
    a.sim_time_s(0.01 * static_cast<double>(k));
    a.q_IB({0.0, 0.0, 0.0, 1.0});
    adcs::msg::BodyRate r;
    r.satellite_id(satellite);
    r.stamp().seq(k);
    adcs::msg::WheelTelemetry h;
    h.satellite_id(satellite);
    h.stamp().seq(k);
    const auto u = static_cast<std::uint32_t>(k);
    w.WriteMessage(att, u, t + 9000, t + 4000, Cdr<adcs::msg::AttitudePubSubType>(a));
    w.WriteMessage(rate, u, t + 9500, t + 2000, Cdr<adcs::msg::BodyRatePubSubType>(r));
    w.WriteMessage(wheels, u, t + 9900, t, Cdr<adcs::msg::WheelTelemetryPubSubType>(h));
  }
  for (std::size_t j = 0; j < answers.size(); ++j) {
    // Written out of order, two at a time swapped: the reader orders them by publish time.
    const std::size_t i = (j ^ 1) < answers.size() ? (j ^ 1) : j;
    adcs::msg::WheelTorqueCommand c = Command(satellite, answers[i]);
    c.stamp().seq(i + 1);
    c.safe_mode(answers[i] == 0);
    if (answers[i] == 0) c.wheel_torque_cmd_nm({0.0, 0.0, 0.0});
    const std::uint64_t t = kT0 + 1'000'000 * i;
    w.WriteMessage(cmds, static_cast<std::uint32_t>(j + 1), t, t,
                   Cdr<adcs::msg::WheelTorqueCommandPubSubType>(c));
  }
  w.Close();
  return path;
}

// Seqs 1..50 answered once each, after three commands before the first sample.
std::vector<std::uint64_t> OncePerSample() {
  std::vector<std::uint64_t> v{0, 0, 0};
  for (std::uint64_t k = 1; k <= 50; ++k) v.push_back(k);
  return v;
}

// The controller's commands of a replay that answered `answers` (as WriteRealtimeRecording's).
std::vector<adcs::msg::WheelTorqueCommand> Replayed(const std::vector<std::uint64_t>& answers) {
  std::vector<adcs::msg::WheelTorqueCommand> v;
  for (const auto seq : answers) {
    v.push_back(Command(1, seq));
    v.back().safe_mode(seq == 0);
    if (seq == 0) v.back().wheel_torque_cmd_nm({0.0, 0.0, 0.0});
  }
  return v;
}

TEST(ReplayRealtimeTest, SamplesInTheWritersOrderSpacedByPublishTime) {
  const RealtimeRecording r = ReadRealtimeRecording(WriteRealtimeRecording("order", 1, OncePerSample()), 1);
  EXPECT_TRUE(r.complete) << r.damage;
  ASSERT_EQ(r.samples.size(), 150u);
  ASSERT_EQ(r.attitude_sim_time_s.size(), 50u);
  // Each instant in the plant's write order: wheels, rate, attitude.
  EXPECT_TRUE(std::holds_alternative<adcs::msg::WheelTelemetry>(r.samples[0].sample));
  EXPECT_TRUE(std::holds_alternative<adcs::msg::BodyRate>(r.samples[1].sample));
  EXPECT_TRUE(std::holds_alternative<adcs::msg::Attitude>(r.samples[2].sample));
  EXPECT_EQ(std::get<adcs::msg::Attitude>(r.samples[5].sample).stamp().seq(), 2u);
  const std::vector<std::int64_t> offsets = SendOffsetsNs(r);
  ASSERT_EQ(offsets.size(), 150u);
  EXPECT_EQ(offsets[0], 0);
  EXPECT_EQ(offsets[1], 2000);
  EXPECT_EQ(offsets[2], 4000);
  EXPECT_EQ(offsets[3], 10'000'000);
  EXPECT_EQ(offsets.back(), 49 * 10'000'000 + 4000);  // from the first sample: no accumulation
  EXPECT_TRUE(std::is_sorted(offsets.begin(), offsets.end()));
  // Commands in the order sent (publish time), though written two at a time swapped.
  ASSERT_EQ(r.commands.size(), 53u);
  for (std::size_t i = 0; i < r.commands.size(); ++i) EXPECT_EQ(r.commands[i].stamp().seq(), i + 1);
}

TEST(ReplayRealtimeTest, TheSameAnswersCompareIdenticalAndTheStartsSafeModeIsNotCompared) {
  const RealtimeRecording r = ReadRealtimeRecording(WriteRealtimeRecording("same", 1, OncePerSample()), 1);
  // The replay's controller waited longer for its first sample: five safe commands, not three.
  std::vector<std::uint64_t> answers{0, 0};
  for (const auto seq : OncePerSample()) answers.push_back(seq);
  const RealtimeComparison c = CompareRealtime(r, Replayed(answers), {});
  EXPECT_FALSE(c.commands.first.has_value());
  EXPECT_EQ(c.commands.compared, 50u);
  EXPECT_EQ(c.before_first_sample_recorded, 3u);
  EXPECT_EQ(c.before_first_sample_replayed, 5u);
  EXPECT_TRUE(c.answered_sequence_identical);
  EXPECT_EQ(c.answered_recorded.size(), 50u);
  EXPECT_EQ(c.seqs_recorded_only, 0u);
  EXPECT_EQ(c.seqs_replayed_only, 0u);
  ASSERT_EQ(c.first_replayed.size(), 50u);
  EXPECT_DOUBLE_EQ(c.first_replayed[9].sim_time_s, 0.10);
}

TEST(ReplayRealtimeTest, AnotherTimingChangesTheAnsweredSequenceNotTheCommonCommands) {
  const RealtimeRecording r = ReadRealtimeRecording(WriteRealtimeRecording("timing", 1, OncePerSample()), 1);
  // Seq 7 answered twice (a cycle before 8 arrived), 20 never (8 and 21 came in one cycle), and
  // the last sample answered until the replay stopped.
  std::vector<std::uint64_t> answers{0};
  for (std::uint64_t k = 1; k <= 50; ++k) {
    if (k != 20) answers.push_back(k);
    if (k == 7) answers.push_back(7);
  }
  answers.insert(answers.end(), {50, 50, 50});
  const RealtimeComparison c = CompareRealtime(r, Replayed(answers), {});
  EXPECT_FALSE(c.commands.first.has_value());  // every seq answered in both: the same command
  EXPECT_EQ(c.commands.compared, 49u);
  EXPECT_EQ(c.seqs_recorded_only, 1u);
  EXPECT_EQ(c.seqs_replayed_only, 0u);
  EXPECT_FALSE(c.answered_sequence_identical);
  ASSERT_TRUE(c.answered_sequence_first_difference.has_value());
  EXPECT_EQ(*c.answered_sequence_first_difference, 7u);  // recorded 8, replayed 7 again
  EXPECT_EQ(c.answered_replayed.size(), 50u);  // 49 + the repeat of 7; the last seq's tail once
}

TEST(ReplayRealtimeTest, AChangedCommandIsTheFirstDivergenceWithItsSeqAndPlantTime) {
  const RealtimeRecording r = ReadRealtimeRecording(WriteRealtimeRecording("diverge", 1, OncePerSample()), 1);
  std::vector<adcs::msg::WheelTorqueCommand> replayed = Replayed(OncePerSample());
  replayed[3 + 11].wheel_torque_cmd_nm()[1] = std::nextafter(-0.5, 0.0);  // seq 12, axis y
  replayed[3 + 30].wheel_torque_cmd_nm()[2] = -1.0;                      // seq 31
  replayed[3 + 40].safe_mode(true);  // seq 41: inputs found too old (timing), not compared
  const RealtimeComparison c = CompareRealtime(r, replayed, {});
  ASSERT_TRUE(c.commands.first.has_value());
  EXPECT_EQ(c.commands.first->seq, 12u);
  EXPECT_EQ(c.commands.first->axis, 1);
  EXPECT_DOUBLE_EQ(c.commands.first->sim_time_s, 0.12);
  EXPECT_DOUBLE_EQ(c.commands.max_abs_difference_nm, 1.25);
  EXPECT_EQ(c.commands.differing_steps, 2u);
  EXPECT_EQ(c.commands.compared, 49u);
  EXPECT_EQ(c.safe_mode_replayed, 1u);
  EXPECT_EQ(c.seqs_recorded_only, 1u);
  EXPECT_TRUE(c.answered_sequence_identical);
}

TEST(ReplayRealtimeTest, OnlyCommandsOfOneInstantsInputsAreCompared) {
  const RealtimeRecording r = ReadRealtimeRecording(WriteRealtimeRecording("mixed", 1, OncePerSample()), 1);
  EXPECT_EQ(r.instant_sent_ns.at(2) - r.instant_sent_ns.at(1), 10'000'000);  // the wheels' publish
  std::vector<adcs::msg::WheelTorqueCommand> replayed = Replayed(OncePerSample());
  std::map<std::uint64_t, std::int64_t> sent_ns;
  for (std::uint64_t k = 1; k <= 50; ++k) sent_ns[k] = static_cast<std::int64_t>(k) * 10'000'000;
  for (auto& c : replayed) {  // each stamped 5 ms after its instant was sent
    c.stamp().mono_ns(static_cast<std::int64_t>(c.answers().seq()) * 10'000'000 + 5'000'000);
  }
  // Seq 9's first command read rate 10 (the cycle fell between rate 10 and attitude 10): a
  // different command, not compared; the second, of seq 9's own inputs, is.
  adcs::msg::WheelTorqueCommand mixed = replayed[3 + 8];
  mixed.rate_seq(10);
  mixed.wheel_torque_cmd_nm()[0] = 7.0;
  replayed.insert(replayed.begin() + 3 + 8, mixed);
  // Seq 20's only command was stamped after instant 21 was sent: it may have read wheels 21.
  replayed[3 + 20].stamp().mono_ns(21 * 10'000'000 + 1);
  replayed[3 + 20].wheel_torque_cmd_nm()[1] = 7.0;
  const RealtimeComparison c = CompareRealtime(r, replayed, sent_ns);
  EXPECT_FALSE(c.commands.first.has_value()) << c.commands.first->seq;
  EXPECT_EQ(c.mixed_inputs_replayed, 2u);
  EXPECT_EQ(c.mixed_inputs_recorded, 0u);
  EXPECT_EQ(c.commands.compared, 49u);
  EXPECT_EQ(c.seqs_recorded_only, 1u);  // seq 20
  EXPECT_FALSE(c.answered_sequence_identical);  // seq 9 answered twice
}

TEST(ReplayRealtimeTest, ARecordingWithoutAttitudeOfTheSatelliteIsRefused) {
  try {
    ReadRealtimeRecording(WriteRealtimeRecording("other", 2, OncePerSample()), 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no 'adcs/attitude' sample of satellite 1 (the recording has satellite(s) 2)"),
              std::string::npos) << e.what();
  }
  try {  // a lockstep recording: sensor sets, no attitude topic
    ReadRealtimeRecording(WriteRecording("rt_lockstep", {}), 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no 'adcs/attitude' sample of satellite 1"), std::string::npos)
        << e.what();
  }
}

TEST(ReplayRealtimeTest, ARecordingWhoseCommandsAnswerNoSampleIsRefused) {
  try {
    ReadRealtimeRecording(WriteRealtimeRecording("no_answer", 1, {0, 0, 0, 99}), 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("answers a recorded attitude sample (4 commands)"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adcs::replay
