// One DDS partition per satellite (deploy/RIG.md "Many satellites") with real participants on
// UDPv4 loopback, DDS domain 88 (no other test uses it): a reader in satellite 1's partition is
// never matched with, hence never sent, satellite 2's samples; an observer in
// EverySatellitePartition() receives both; and the rig processes' participants take their
// partition from --satellite. Counts only, no timing.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/dds/rig_options.h"
#include "adcs/idl/topics.h"
#include "eventually.h"

namespace adcs::dds {
namespace {

using AttitudeReader = Reader<adcs::msg::AttitudePubSubType>;
using AttitudeWriter = Writer<adcs::msg::AttitudePubSubType>;
using test_support::Eventually;

constexpr std::uint32_t kDomain = 88;
// Discovery takes well under a second on loopback; 10 s for a loaded 2-core machine.
constexpr std::chrono::seconds kDiscovery{10};
constexpr std::uint64_t kSamples = 20;

ParticipantOptions In(const std::string& partition, const std::string& name) {
  ParticipantOptions o{kDomain, adcs::idl::qos::kUdpLoopback, name};
  o.partition = partition;
  return o;
}

// Samples taken by one reader, by the satellite id they carry.
struct Counts {
  std::atomic<std::uint64_t> satellite_1{0};
  std::atomic<std::uint64_t> satellite_2{0};
  AttitudeReader::OnSample Counter() {
    return [this](const adcs::msg::Attitude& a, const fdds::SampleInfo&, std::int64_t) {
      if (a.satellite_id() == 1) satellite_1.fetch_add(1);
      if (a.satellite_id() == 2) satellite_2.fetch_add(1);
    };
  }
};

adcs::msg::Attitude Sample(std::uint32_t satellite_id, std::uint64_t seq) {
  adcs::msg::Attitude a;
  a.satellite_id(satellite_id);
  a.stamp().seq(seq);
  a.q_IB({0.0, 0.0, 0.0, 1.0});
  return a;
}

TEST(PartitionTest, NamesComeFromTheSatelliteId) {
  EXPECT_EQ(SatellitePartition(1), "satellite-1");
  EXPECT_EQ(SatellitePartition(16), "satellite-16");
  EXPECT_EQ(EverySatellitePartition(), "satellite-*");
  // ParticipantOptions' default: satellite 1's, as --satellite's default.
  EXPECT_EQ(ParticipantOptions{}.partition, SatellitePartition(1));

  // The rig processes (plant_sim, controller, wheel_bridge, adcs_replay): --satellite's.
  CLI::App app;
  RigOptions options;
  AddRigOptions(app, options);
  app.parse(std::vector<std::string>{"7", "--satellite"});  // CLI11 takes them last first
  EXPECT_EQ(EffectiveParticipant(options, "controller").partition, "satellite-7");
}

TEST(PartitionTest, ASatellitesReaderGetsNoOtherSatellitesSamplesAnObserverGetsAll) {
  LoadQosFile(ADCS_SOURCE_DIR "/deploy/qos/adcs_qos.xml");
  // GIVEN satellite 1's and satellite 2's writers, each in its satellite's partition, a reader
  // in satellite 1's and an observer in every satellite's
  Participant one(In(SatellitePartition(1), "partition_test_1"));
  Participant two(In(SatellitePartition(2), "partition_test_2"));
  Participant reader_side(In(SatellitePartition(1), "partition_test_reader"));
  Participant observer_side(In(EverySatellitePartition(), "partition_test_observer"));
  Counts own, observed;
  AttitudeReader reader(reader_side, idl::kAttitudeTopic, idl::qos::kLockstepReader,
                        own.Counter());
  AttitudeReader observer(observer_side, idl::kAttitudeTopic, idl::qos::kLockstepReader,
                          observed.Counter());
  AttitudeWriter writer_1(one, idl::kAttitudeTopic, idl::qos::kLockstepWriter);
  AttitudeWriter writer_2(two, idl::kAttitudeTopic, idl::qos::kLockstepWriter);
  // Satellite 2's writer matches the observer alone; satellite 1's both readers.
  ASSERT_TRUE(Eventually([&] { return writer_1.matched() == 2 && writer_2.matched() == 1; },
                         kDiscovery))
      << "writer 1 matched " << writer_1.matched() << ", writer 2 " << writer_2.matched();
  ASSERT_TRUE(Eventually([&] { return observer.matched() == 2 && reader.matched() == 1; },
                         kDiscovery))
      << "observer matched " << observer.matched() << ", reader " << reader.matched();

  // WHEN each writes kSamples samples of its own satellite, one at a time (reliable, but the
  // lockstep profiles keep the last sample of an instance only)
  for (std::uint64_t seq = 1; seq <= kSamples; ++seq) {
    auto a1 = Sample(1, seq);
    auto a2 = Sample(2, seq);
    ASSERT_TRUE(writer_1.Write(a1));
    ASSERT_TRUE(writer_2.Write(a2));
    // THEN the observer receives both satellites' samples, satellite 1's reader its own
    ASSERT_TRUE(Eventually([&] {
      return observed.satellite_1.load() == seq && observed.satellite_2.load() == seq &&
             own.satellite_1.load() == seq;
    }, kDiscovery)) << "sample " << seq << ": the observer has " << observed.satellite_1.load()
                    << " and " << observed.satellite_2.load() << ", the reader "
                    << own.satellite_1.load();
  }
  // and none of satellite 2's: it was never matched with satellite 2's writer.
  EXPECT_EQ(own.satellite_2.load(), 0U);
  EXPECT_EQ(reader.matched_total(), 1);
}

}  // namespace
}  // namespace adcs::dds
