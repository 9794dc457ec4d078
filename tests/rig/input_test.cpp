// dds::Input, the one input of every rig process, over real Fast DDS on UDPv4 loopback (domains
// 125, 58, 59, 60, one per test): a reliable writer sends valid and bad samples; only the valid, newer ones reach the
// slot, each rejection is counted under its reason, and a WakingSlot wakes its loop once per
// admitted sample. Counts are compared with what the writer sent (reliable, so none is lost).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "adcs/dds/input.h"
#include "adcs/dds/qos_file.h"
#include "adcs/dds/received.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/loop_wakeup.h"
#include "child_process.h"
#include "eventually.h"

namespace adcs {
namespace {

// ctest runs each test of this file as a process of its own, two at a time: each test has a
// domain of its own (sharing one, a test's writers were the other's strangers: they count
// rejections, deadline misses and writers of satellite 1's commands).
constexpr std::uint32_t kDomain = 125;
constexpr std::uint32_t kWakingDomain = 58;
constexpr std::uint32_t kForeignInstanceDomain = 59;
constexpr std::uint32_t kOwnershipDomain = 60;

std::uint32_t DomainOfThisTest() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  if (name == "TheCommandInputKeepsTheNewestAndWakesTheLoopOncePerAdmittedCommand") {
    return kWakingDomain;
  }
  if (name == "AnotherSatellitesQuietInstanceIsNoDeadlineMissOfOurs") return kForeignInstanceDomain;
  if (name == "OnlyTheStrongestWritersCommandsAreUsedAndTheNextTakesOverAtItsDeadline") {
    return kOwnershipDomain;
  }
  return kDomain;
}
constexpr std::uint32_t kSatellite = 1;
using rigtest::SourcePath;

struct Seen {
  std::uint64_t seq;
  std::int64_t rx_mono_ns;
};

Seen SeenOf(const adcs::msg::WheelTorqueCommand& s, std::int64_t rx_ns) { return {s.stamp().seq(), rx_ns}; }

class InputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dds::LoadQosFile(SourcePath("deploy/qos/adcs_qos.xml"));
    participant_ = std::make_unique<dds::Participant>(
        dds::ParticipantOptions{DomainOfThisTest(), adcs::idl::qos::kUdpLoopback, "input_test"});
  }

  /// Sends: seq 1 valid, 2 NaN, 3 another satellite, 1 again (stale), 4 valid, 4 again.
  void SendTheSequence(dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>& writer) {
    const auto send = [&](std::uint64_t seq, double torque_nm, std::uint32_t satellite) {
      adcs::msg::WheelTorqueCommand c;
      c.satellite_id(satellite);
      c.stamp().seq(seq);
      c.stamp().mono_ns(static_cast<std::int64_t>(seq) * 1000);
      c.answers().seq(seq + 100);
      c.wheel_torque_cmd_nm({torque_nm, -torque_nm, 0.5 * torque_nm});
      c.sliding_variable({0.1, 0.2, 0.3});
      ASSERT_TRUE(writer.Write(c));
    };
    send(1, 0.01, kSatellite);
    send(2, std::numeric_limits<double>::quiet_NaN(), kSatellite);
    send(3, 0.03, kSatellite + 1);
    send(1, 0.01, kSatellite);
    send(4, 0.04, kSatellite);
    send(4, 0.04, kSatellite);
  }

  std::unique_ptr<dds::Participant> participant_;
};

template <typename In>
void ExpectTheRejections(In& input) {
  // Reliable: every sample arrives; wait until all six were seen (admitted + rejected).
  test_support::Eventually([&] { return input.faults().total() >= 4; },
                           std::chrono::milliseconds(10'000));
  EXPECT_EQ(input.faults().count(dds::SampleFault::kNonFinite), 1U);
  EXPECT_EQ(input.faults().count(dds::SampleFault::kWrongSatellite), 1U);
  EXPECT_EQ(input.faults().count(dds::SampleFault::kStaleSequence), 2U);  // 1 again, 4 again
  EXPECT_EQ(input.faults().total(), 4U);
}

TEST_F(InputTest, OnlyValidNewerSamplesReachTheSinkAndEachRejectionIsCounted) {
  std::mutex mutex;
  std::vector<Seen> seen;
  dds::Input<adcs::msg::WheelTorqueCommandPubSubType, Seen, dds::CallbackSink<Seen>> input(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kLockstepReader, kSatellite, &SeenOf,
      [&](const Seen& s) {
        const std::lock_guard<std::mutex> lock(mutex);
        seen.push_back(s);
      });
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> writer(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kLockstepWriter);
  ASSERT_TRUE(writer.WaitForMatch(1, std::chrono::seconds(10)));
  ASSERT_EQ(input.matched(), 1);
  SendTheSequence(writer);
  ExpectTheRejections(input);
  const std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(seen.size(), 2U);
  EXPECT_EQ(seen[0].seq, 1U);
  EXPECT_EQ(seen[1].seq, 4U);
  EXPECT_GT(seen[0].rx_mono_ns, 0);
  EXPECT_GE(seen[1].rx_mono_ns, seen[0].rx_mono_ns);
}

TEST_F(InputTest, TheCommandInputKeepsTheNewestAndWakesTheLoopOncePerAdmittedCommand) {
  rt::LoopWakeup wakeup;
  const std::uint32_t before = wakeup.count();
  dds::TorqueCommandInput<dds::WakingSlot<ReceivedTorqueCommand>> input(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kLockstepReader, kSatellite,
      &dds::TorqueCommandOf, wakeup);
  EXPECT_FALSE(input.latest().Load().has_value());
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> writer(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kLockstepWriter);
  ASSERT_TRUE(writer.WaitForMatch(1, std::chrono::seconds(10)));
  SendTheSequence(writer);
  ExpectTheRejections(input);
  EXPECT_EQ(input.latest().stores(), 2U);
  EXPECT_EQ(wakeup.count() - before, 2U);
  const auto c = input.latest().Load();
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->stamp.seq, 4U);
  EXPECT_EQ(c->stamp.mono_ns, 4000);
  EXPECT_EQ(c->answers.seq, 104U);
  EXPECT_DOUBLE_EQ(c->wheel_torque_cmd_nm[0], 0.04);
  EXPECT_DOUBLE_EQ(c->wheel_torque_cmd_nm[1], -0.04);
  EXPECT_DOUBLE_EQ(c->sliding_variable[2], 0.3);
  EXPECT_EQ(c->order, 0U);  // the receiver's to set
  EXPECT_GT(c->rx_mono_ns, 0);
}

// Fast DDS reports a requested deadline miss for every instance a reader has seen. A stranger
// that sends a burst of another satellite's commands and goes quiet (issue #14: 98 samples left a
// controller in and out of safe mode every 50 ms for the rest of the run) must not count as a
// miss of ours; our own instance's misses still count.
TEST_F(InputTest, AnotherSatellitesQuietInstanceIsNoDeadlineMissOfOurs) {
  dds::TorqueCommandInput<dds::LatestSlot<ReceivedTorqueCommand>> input(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandReader, kSatellite,
      &dds::TorqueCommandOf);
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> writer(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandWriter);
  ASSERT_TRUE(writer.WaitForMatch(1, std::chrono::seconds(10)));
  const auto send = [&](std::uint64_t seq, std::uint32_t satellite) {
    adcs::msg::WheelTorqueCommand c;
    c.satellite_id(satellite);
    c.stamp().seq(seq);
    c.wheel_torque_cmd_nm({0.01, 0.02, 0.03});
    ASSERT_TRUE(writer.Write(c));
  };
  // 10 s bounds a loaded machine's delay, while a quiet instance misses its 50 ms deadline about
  // 20 times a second.
  constexpr std::chrono::milliseconds kMisses{10'000};
  // GIVEN a burst of 98 commands for another satellite, then silence
  constexpr std::uint64_t kStrangerSamples = 98;
  for (std::uint64_t seq = 1; seq <= kStrangerSamples; ++seq) send(seq, kSatellite + 1);
  // THEN its quiet instance misses its deadline, and those misses are counted apart;
  test_support::Eventually([&] { return input.foreign_deadline_misses() >= 3; }, kMisses);
  EXPECT_GE(input.foreign_deadline_misses(), 3U);
  // none is a miss of ours: our satellite's instance has not been seen, so Fast DDS cannot
  // report a miss of it (before the fix, each of the stranger's misses counted here);
  EXPECT_EQ(input.deadline_misses(), 0U);
  // each of the stranger's samples that arrived was rejected as another satellite's.
  const std::uint64_t wrong = input.faults().count(dds::SampleFault::kWrongSatellite);
  EXPECT_GE(wrong, 1U);
  EXPECT_LE(wrong, kStrangerSamples);
  EXPECT_FALSE(input.latest().Load().has_value());
  // WHEN our own satellite's commands arrive and then stop
  for (std::uint64_t seq = 1; seq <= 5; ++seq) send(seq, kSatellite);
  // THEN our instance's deadline misses count again.
  test_support::Eventually([&] { return input.deadline_misses() >= 1; }, kMisses);
  EXPECT_GE(input.deadline_misses(), 1U);
  EXPECT_TRUE(input.latest().Load().has_value());
}

// One owner per command stream (issue #14): the real-time topics are EXCLUSIVE. Of two writers
// of our satellite's commands, only the stronger one's samples are used, never mixed with the
// other's; when it falls silent, the weaker one takes over at the reader's deadline (counted as
// a handover), and the stronger one takes the stream back with its first sample.
TEST_F(InputTest, OnlyTheStrongestWritersCommandsAreUsedAndTheNextTakesOverAtItsDeadline) {
  std::mutex mutex;
  std::vector<double> used;  // wheel 0's torque of each admitted command: which writer sent it
  dds::TorqueCommandInput<dds::CallbackSink<ReceivedTorqueCommand>> input(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandReader, kSatellite,
      &dds::TorqueCommandOf, [&](const ReceivedTorqueCommand& c) {
        const std::lock_guard<std::mutex> lock(mutex);
        used.push_back(c.wheel_torque_cmd_nm[0]);
      });
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> primary(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandWriter);
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> standby(
      *participant_, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandWriter,
      idl::qos::kStandbyOwnershipStrength);
  ASSERT_TRUE(primary.WaitForMatch(1, std::chrono::seconds(10)));
  ASSERT_TRUE(standby.WaitForMatch(1, std::chrono::seconds(10)));
  constexpr double kPrimary = 0.01, kStandby = 0.05;
  std::uint64_t seq = 0;
  const auto send = [&](auto& writer, double torque_nm) {
    adcs::msg::WheelTorqueCommand c;
    c.satellite_id(kSatellite);
    c.stamp().seq(++seq);
    c.wheel_torque_cmd_nm({torque_nm, 0.0, 0.0});
    ASSERT_TRUE(writer.Write(c));
  };
  const auto count = [&](double marker) {
    const std::lock_guard<std::mutex> lock(mutex);
    return std::count(used.begin(), used.end(), marker);
  };
  const auto last = [&] {
    const std::lock_guard<std::mutex> lock(mutex);
    return used.empty() ? 0.0 : used.back();
  };
  // 10 s bounds a loaded machine's delays; the deadline (50 ms) is what the handover waits for.
  constexpr std::chrono::milliseconds kWait{10'000};
  // GIVEN the primary owns the stream (its first command is in)
  send(primary, kPrimary);
  test_support::Eventually([&] { return count(kPrimary) >= 1; }, kWait);
  ASSERT_GE(count(kPrimary), 1);
  // WHEN both publish, 10 ms apart, for 0.3 s
  for (int k = 0; k < 30; ++k) {
    send(primary, kPrimary);
    send(standby, kStandby);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // THEN both writers are counted and none of the standby's commands is used (best effort may
  // lose a few of the primary's), unless the primary missed a deadline (a host stall over
  // 40 ms between two sends: the standby may take over then, and the primary takes it back).
  EXPECT_EQ(input.writers_matched_total(), 2);
  if (input.deadline_misses() == 0) {
    EXPECT_EQ(count(kStandby), 0);
    EXPECT_EQ(input.handovers(), 0U);
  }
  const std::uint64_t handovers_before = input.handovers();
  // WHEN the primary falls silent and the standby goes on
  const auto standby_until = [&](const std::function<bool()>& done) {
    const auto end = std::chrono::steady_clock::now() + kWait;
    while (!done() && std::chrono::steady_clock::now() < end) {
      send(standby, kStandby);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  };
  standby_until([&] { return count(kStandby) >= 5; });
  // THEN the standby's commands are used from the primary's deadline miss on: a handover.
  EXPECT_GE(count(kStandby), 5);
  EXPECT_GE(input.handovers(), handovers_before + 1);
  EXPECT_GE(input.deadline_misses(), 1U);
  EXPECT_EQ(last(), kStandby);
  const std::uint64_t handovers_to_standby = input.handovers();
  // WHEN the primary returns THEN it takes the stream back with its first command.
  const long primary_before = count(kPrimary);
  for (const auto end = std::chrono::steady_clock::now() + kWait;
       count(kPrimary) == primary_before && std::chrono::steady_clock::now() < end;) {
    send(primary, kPrimary);  // (best effort: until one is in)
    send(standby, kStandby);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_GT(count(kPrimary), primary_before);
  EXPECT_GE(input.handovers(), handovers_to_standby + 1);
  EXPECT_EQ(last(), kPrimary);
  // AND never mixed: after the primary's return only its commands are used (it keeps it).
  const long standby_before = count(kStandby);
  const std::uint64_t misses_before = input.deadline_misses();
  for (int k = 0; k < 10; ++k) {
    send(primary, kPrimary);
    send(standby, kStandby);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (input.deadline_misses() == misses_before) {
    EXPECT_EQ(count(kStandby), standby_before);
  }
}

}  // namespace
}  // namespace adcs
