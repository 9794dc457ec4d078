// The recorder library against a real Fast DDS writer on loopback (DDS domain 79): what it
// writes for each sample (CDR bytes, sequence, log and publish times), the clock channel, the
// satellite filter and the adcs.recorder metadata.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <thread>
#include <vector>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/cdr.h"
#include "adcs/mcap/reader.h"
#include "adcs/recorder/recorder.h"

namespace adcs::recorder {
namespace {

constexpr std::uint32_t kDomain = 79;

class RecorderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dds::LoadQosFile(ADCS_SOURCE_DIR "/deploy/qos/adcs_qos.xml");
    dds::LoadQosFile(ADCS_SOURCE_DIR "/monitor/qos/monitor_qos.xml");
  }
  std::string Path(const char* name) {
    return (std::filesystem::temp_directory_path() /
            (std::string("recorder_test_") + std::to_string(::getpid()) + "_" + name))
        .string();
  }
};

// Publishes `count` attitude samples of `satellite`, seq 1.., 1 ms apart.
void Publish(dds::Writer<adcs::msg::AttitudePubSubType>& w, std::uint32_t satellite, int count) {
  adcs::msg::Attitude a;
  a.satellite_id(satellite);
  for (int i = 1; i <= count; ++i) {
    a.stamp().seq(static_cast<std::uint64_t>(i));
    a.stamp().mono_ns(rt::NowNs());
    a.sim_time_s(0.01 * i);
    w.Write(a);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST_F(RecorderTest, WritesEachSampleAsItsCdrWithTimesClockAndCountsAndFiltersSatellites) {
  const std::string path = Path("a.mcap");
  RecorderOptions o;
  o.participant.domain_id = kDomain;
  o.clock = dds::ClockMode::kLockstep;
  o.out_path = path;
  o.satellites = 1;
  Recorder recorder(o);
  dds::ParticipantOptions p;
  p.domain_id = kDomain;
  p.name = "recorder_test_writer";
  dds::Participant participant(p);
  dds::Writer<adcs::msg::AttitudePubSubType> writer(participant, idl::kAttitudeTopic,
                                                    idl::qos::kLockstepWriter);
  ASSERT_TRUE(writer.WaitForMatch(1, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the reader's side too
  const std::int64_t before_real_ns = rt::RealNowNs();
  Publish(writer, 1, 100);
  Publish(writer, 2, 30);  // not recorded: satellites 1..1
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  recorder.Stop();

  std::map<std::string, ChannelCounts> counts;
  for (const ChannelCounts& c : recorder.counts()) counts[c.topic] = c;
  EXPECT_EQ(counts[idl::kAttitudeTopic].received, 100u);
  EXPECT_EQ(counts[idl::kAttitudeTopic].written, 100u);
  EXPECT_EQ(counts[idl::kAttitudeTopic].dropped, 0u);
  EXPECT_EQ(counts[idl::kAttitudeTopic].foreign, 30u);

  mcap::Reader reader(path);
  std::vector<mcap::MessageView> attitude;
  std::vector<std::vector<std::uint8_t>> bytes;
  std::vector<std::pair<std::int64_t, std::int64_t>> clock;  // monotonic, realtime
  std::uint16_t attitude_id = 0xFFFF, clock_id = 0xFFFF;
  mcap::ReadResult r = reader.ReadMessages({});
  ASSERT_TRUE(r.complete) << r.reason;
  for (const auto& [id, c] : reader.channels()) {
    if (c.topic == idl::kAttitudeTopic) attitude_id = id;
    if (c.topic == "adcs/recorder/clock") clock_id = id;
  }
  ASSERT_NE(attitude_id, 0xFFFF);
  ASSERT_NE(clock_id, 0xFFFF);
  EXPECT_EQ(reader.channels().at(attitude_id).metadata.at("satellite"), "1..1");
  EXPECT_EQ(reader.channels().at(attitude_id).metadata.at("qos_profile"), "lockstep_writer");
  r = reader.ReadMessages([&](const mcap::MessageView& m) {
    if (m.channel_id == attitude_id) {
      attitude.push_back(m);
      bytes.emplace_back(m.data.begin(), m.data.end());
    }
    if (m.channel_id == clock_id) {
      ASSERT_EQ(m.data.size(), 20u);
      std::int64_t mono = 0, real = 0;
      std::memcpy(&mono, m.data.data() + 4, 8);
      std::memcpy(&real, m.data.data() + 12, 8);
      clock.emplace_back(mono, real);
      EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(real));
    }
  });
  ASSERT_TRUE(r.complete) << r.reason;
  ASSERT_EQ(attitude.size(), 100u);
  for (std::size_t i = 0; i < attitude.size(); ++i) {
    EXPECT_EQ(attitude[i].sequence, i + 1);  // the per-channel counter
    EXPECT_GE(attitude[i].log_time_ns, static_cast<std::uint64_t>(before_real_ns));
    // The writer's source_timestamp: before its receipt (one host, one clock).
    EXPECT_LE(attitude[i].publish_time_ns, attitude[i].log_time_ns);
    EXPECT_GE(attitude[i].publish_time_ns, static_cast<std::uint64_t>(before_real_ns));
    ASSERT_EQ(bytes[i][1], 0x01);  // CDR little endian encapsulation
    const auto decoded = adcs::idl::FromCdr<adcs::msg::AttitudePubSubType>(bytes[i]);
    ASSERT_TRUE(decoded.has_value());
    const adcs::msg::Attitude& a = *decoded;
    EXPECT_EQ(a.satellite_id(), 1u);
    EXPECT_EQ(a.stamp().seq(), i + 1);
    EXPECT_DOUBLE_EQ(a.sim_time_s(), 0.01 * static_cast<double>(i + 1));
  }
  // Clock samples at the start and the stop at least, monotonic and realtime both advancing.
  ASSERT_GE(clock.size(), 2u);
  EXPECT_GT(clock.back().first, clock.front().first);
  EXPECT_GT(clock.back().second, clock.front().second);

  const mcap::Metadata* meta = nullptr;
  for (const auto& m : reader.metadata()) {
    if (m.name == "adcs.recorder") meta = &m;
  }
  ASSERT_NE(meta, nullptr);
  EXPECT_EQ(meta->metadata.at("queue_capacity"), std::to_string(Recorder::kQueueCapacity));
  EXPECT_EQ(meta->metadata.at("adcs/attitude.written"), "100");
  EXPECT_EQ(meta->metadata.at("adcs/attitude.dropped"), "0");
  EXPECT_EQ(meta->metadata.at("adcs/attitude.foreign"), "30");
  EXPECT_EQ(meta->metadata.at("satellites"), "1..1");
  std::filesystem::remove(path);
}

// Lockstep with the loop's topics alone: the sensor set is read and recorded, while the observer
// copies (attitude here) get no reader, so a lockstep plant does not write them at all.
TEST_F(RecorderTest, TheLoopTopicsAloneReadNoObserverCopyAndAreForLockstepOnly) {
  const std::string path = Path("loop.mcap");
  RecorderOptions o;
  o.participant.domain_id = kDomain;
  o.clock = dds::ClockMode::kLockstep;
  o.out_path = path;
  o.lockstep_loop_topics_only = true;
  Recorder recorder(o);
  dds::ParticipantOptions p;
  p.domain_id = kDomain;
  p.name = "recorder_test_loop_writer";
  dds::Participant participant(p);
  dds::Writer<adcs::msg::SensorSetPubSubType> sets(participant, idl::kSensorSetTopic,
                                                   idl::qos::kLockstepWriter);
  dds::Writer<adcs::msg::AttitudePubSubType> attitude(participant, idl::kAttitudeTopic,
                                                      idl::qos::kLockstepWriter);
  // The sensor set's reader of the recorder (the counter of its own side), and what it took.
  const auto of_sets = [&](const auto& values) {
    const std::vector<ChannelCounts> channels = recorder.counts();
    for (std::size_t i = 0; i < channels.size(); ++i) {
      if (channels[i].topic == idl::kSensorSetTopic) return values[i];
    }
    ADD_FAILURE() << "no sensor set channel";
    return values[0];
  };
  const auto wait_for = [](const auto& done) {  // generous: a loaded host delays discovery
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!done() && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return done();
  };
  ASSERT_TRUE(sets.WaitForMatch(1, std::chrono::seconds(10)));
  // Matching is seen from each side on its own: the recorder's reader must have the writer too,
  // or a best-effort reader drops what comes first.
  ASSERT_TRUE(wait_for([&] { return of_sets(recorder.matched()) > 0; }));
  // Both writers were announced together: the recorder matched one, so it had the other too.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(attitude.matched(), 0);
  adcs::msg::SensorSet set;
  set.satellite_id(1);
  for (int i = 1; i <= 20; ++i) {
    set.stamp().seq(static_cast<std::uint64_t>(i));
    sets.Write(set);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(wait_for([&] { return of_sets(recorder.counts()).received >= 20u; }));
  recorder.Stop();

  mcap::Reader reader(path);
  ASSERT_TRUE(reader.ReadMessages({}).complete);  // reads the channels
  std::map<std::string, std::uint16_t> id_of;
  for (const auto& [id, c] : reader.channels()) id_of[c.topic] = id;
  EXPECT_EQ(id_of.count(idl::kAttitudeTopic), 0u);
  EXPECT_EQ(id_of.count(idl::kBodyRateTopic), 0u);
  EXPECT_EQ(id_of.count(idl::kWheelTelemetryTopic), 0u);
  EXPECT_EQ(id_of.count(idl::kCommandReceiptTopic), 0u);
  ASSERT_EQ(id_of.count(idl::kSensorSetTopic), 1u);
  EXPECT_EQ(id_of.count(idl::kWheelTorqueCommandTopic), 1u);
  EXPECT_EQ(id_of.count(idl::kMeasuredWheelTelemetryTopic), 1u);
  std::size_t recorded = 0;
  const std::uint16_t set_id = id_of[idl::kSensorSetTopic];
  const mcap::ReadResult r = reader.ReadMessages([&](const mcap::MessageView& m) {
    if (m.channel_id == set_id) ++recorded;
  });
  ASSERT_TRUE(r.complete) << r.reason;
  EXPECT_EQ(recorded, 20u);  // as the attitude samples above
  const mcap::Metadata* meta = nullptr;
  for (const auto& m : reader.metadata()) {
    if (m.name == "adcs.recorder") meta = &m;
  }
  ASSERT_NE(meta, nullptr);
  EXPECT_EQ(meta->metadata.at("topics").rfind("loop:", 0), 0u) << meta->metadata.at("topics");
  std::filesystem::remove(path);

  o.clock = dds::ClockMode::kRealtime;
  o.out_path = Path("loop-realtime.mcap");
  try {
    Recorder refused(o);
    FAIL() << "the loop's topics alone accepted in realtime";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lockstep"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(o.out_path));
}

// On the process's own participant (the controller's --record): its own writer's samples reach
// the recorder in-process, every one, and the participant outlives the recorder's readers.
TEST_F(RecorderTest, OnTheProcessOwnParticipantItsWritersSamplesAreRecordedInProcess) {
  dds::ParticipantOptions p;
  p.domain_id = kDomain;
  p.name = "recorder_test_shared";
  dds::Participant participant(p);
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> commands(
      participant, idl::kWheelTorqueCommandTopic, idl::qos::kLockstepWriter);
  const std::string path = Path("shared.mcap");
  RecorderOptions o;
  o.clock = dds::ClockMode::kLockstep;
  o.out_path = path;
  o.lockstep_loop_topics_only = true;
  o.shared_participant = &participant;
  o.recorded_in = "the test process";
  {
    Recorder recorder(o);
    ASSERT_TRUE(commands.WaitForMatch(1, std::chrono::seconds(10)));
    adcs::msg::WheelTorqueCommand c;
    c.satellite_id(1);
    for (int i = 1; i <= 500; ++i) {  // back to back: in-process delivery loses none
      c.stamp().seq(static_cast<std::uint64_t>(i));
      commands.Write(c);
    }
    recorder.Stop();
    for (const ChannelCounts& n : recorder.counts()) {
      if (n.topic == idl::kWheelTorqueCommandTopic) {
        EXPECT_EQ(n.received, 500u);
        EXPECT_EQ(n.written + n.dropped, 500u);
      }
    }
  }
  // The recorder's reader went with it, and the writer lives on: the writer learns of the
  // removal asynchronously, even in-process (seen still matched right after, under ASan).
  const auto unmatched_by = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (commands.matched() != 0 && std::chrono::steady_clock::now() < unmatched_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(commands.matched(), 0);
  mcap::Reader reader(path);
  std::uint16_t command_id = 0;
  ASSERT_TRUE(reader.ReadMessages({}).complete);
  for (const auto& [id, ch] : reader.channels()) {
    if (ch.topic == idl::kWheelTorqueCommandTopic) command_id = id;
  }
  std::uint64_t last_seq = 0, recorded = 0;
  const mcap::ReadResult r = reader.ReadMessages([&](const mcap::MessageView& m) {
    if (m.channel_id != command_id) return;
    const auto c = adcs::idl::FromCdr<adcs::msg::WheelTorqueCommandPubSubType>(
        std::span<const std::uint8_t>(m.data.data(), m.data.size()));
    ASSERT_TRUE(c.has_value());
    EXPECT_GT(c->stamp().seq(), last_seq);
    last_seq = c->stamp().seq();
    ++recorded;
  });
  ASSERT_TRUE(r.complete) << r.reason;
  EXPECT_GT(recorded, 0u);
  const mcap::Metadata* meta = nullptr;
  for (const auto& m : reader.metadata()) {
    if (m.name == "adcs.recorder") meta = &m;
  }
  ASSERT_NE(meta, nullptr);
  EXPECT_EQ(meta->metadata.at("recorded_in"), "the test process");
  EXPECT_EQ(meta->metadata.at("domain"), std::to_string(kDomain));
  EXPECT_EQ(meta->metadata.at(std::string(idl::kWheelTorqueCommandTopic) + ".written"),
            std::to_string(recorded));
  std::filesystem::remove(path);
}

TEST_F(RecorderTest, AnUnwritableFileIsAClearErrorBeforeAnyDds) {
  RecorderOptions o;
  o.participant.domain_id = kDomain;
  o.out_path = "/nonexistent-adcs-dir/x.mcap";
  try {
    Recorder recorder(o);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-adcs-dir/x.mcap"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace adcs::recorder
