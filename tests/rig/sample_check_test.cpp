// The boundary checks every incoming sample goes through (common/dds/sample_check.h).
#include "adcs/dds/sample_check.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

namespace adcs::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

fdds::InstanceHandle_t Writer(std::uint8_t id) {
  fdds::InstanceHandle_t h;
  h.value[0] = id;
  return h;
}

adcs::msg::Attitude UnitAttitude() {
  adcs::msg::Attitude a;
  a.satellite_id(1);
  a.q_IB({0.5, 0.5, 0.5, 0.5});
  return a;
}

TEST(SampleCheckTest, AcceptsAValidAttitude) {
  EXPECT_EQ(CheckContent(UnitAttitude(), 1), SampleFault::kNone);
}

TEST(SampleCheckTest, RejectsAnotherSatellite) {
  // GIVEN a valid sample of satellite 1, WHEN satellite 2 checks it, THEN it is not ours.
  EXPECT_EQ(CheckContent(UnitAttitude(), 2), SampleFault::kWrongSatellite);
}

TEST(SampleCheckTest, RejectsNanAndInf) {
  auto a = UnitAttitude();
  a.q_IB()[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckContent(a, 1), SampleFault::kNonFinite);
  adcs::msg::BodyRate r;
  r.satellite_id(1);
  r.w_IB_B({0.0, std::numeric_limits<double>::infinity(), 0.0});
  EXPECT_EQ(CheckContent(r, 1), SampleFault::kNonFinite);
  adcs::msg::WheelTorqueCommand c;
  c.satellite_id(1);
  c.wheel_torque_cmd_nm({0.0, 0.0, -std::numeric_limits<double>::infinity()});
  EXPECT_EQ(CheckContent(c, 1), SampleFault::kNonFinite);
}

TEST(SampleCheckTest, RejectsQuaternionFarFromUnitNormButNotRoundOff) {
  auto a = UnitAttitude();
  a.q_IB({0.0, 0.0, 0.0, 1.0 + 0.5 * kUnitQuaternionTolerance});
  EXPECT_EQ(CheckContent(a, 1), SampleFault::kNone);
  a.q_IB({0.0, 0.0, 0.0, 1.0 + 2.0 * kUnitQuaternionTolerance});
  EXPECT_EQ(CheckContent(a, 1), SampleFault::kNotUnitQuaternion);
  a.q_IB({0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(CheckContent(a, 1), SampleFault::kNotUnitQuaternion);
}

TEST(SampleCheckTest, WheelTemperatureMayBeNanButMomentumMayNot) {
  adcs::msg::WheelTelemetry w;
  w.satellite_id(1);
  w.wheels()[0].temperature_c(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(CheckContent(w, 1), SampleFault::kNone);
  w.wheels()[1].momentum_nms(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(CheckContent(w, 1), SampleFault::kNonFinite);
}

TEST(SampleCheckTest, SensorSetIsCheckedLikeItsThreeParts) {
  // GIVEN a valid lockstep sensor set
  adcs::msg::SensorSet set;
  set.satellite_id(1);
  set.q_IB({0.5, 0.5, 0.5, 0.5});
  EXPECT_EQ(CheckContent(set, 1), SampleFault::kNone);
  EXPECT_EQ(CheckContent(set, 2), SampleFault::kWrongSatellite);
  // WHEN any part of it is bad THEN the whole set is rejected, for the part's reason.
  auto bad = set;
  bad.h_w_B()[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckContent(bad, 1), SampleFault::kNonFinite);
  bad = set;
  bad.w_IB_B()[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(CheckContent(bad, 1), SampleFault::kNonFinite);
  bad = set;
  bad.q_IB({0.0, 0.0, 0.0, 1.0 + 2.0 * kUnitQuaternionTolerance});
  EXPECT_EQ(CheckContent(bad, 1), SampleFault::kNotUnitQuaternion);
}

TEST(AdmitTest, CountsTheRejectionAndNeverAdvancesTheGateOnABadSample) {
  // GIVEN a gate that accepted seq 1
  SequenceGate gate;
  FaultCounters faults("adcs/attitude");
  fdds::SampleInfo info;
  info.publication_handle = Writer(1);
  auto a = UnitAttitude();
  a.stamp().seq(1);
  ASSERT_TRUE(Admit(a, info, 1, gate, faults));
  // WHEN seq 2 arrives with a NaN THEN it is rejected and counted, and a valid seq 2 still passes.
  a.stamp().seq(2);
  a.q_IB()[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Admit(a, info, 1, gate, faults));
  EXPECT_EQ(faults.count(SampleFault::kNonFinite), 1U);
  a.q_IB({0.5, 0.5, 0.5, 0.5});
  EXPECT_TRUE(Admit(a, info, 1, gate, faults));
  // AND a repeat of seq 2 is stale.
  EXPECT_FALSE(Admit(a, info, 1, gate, faults));
  EXPECT_EQ(faults.count(SampleFault::kStaleSequence), 1U);
}

TEST(SequenceGateTest, AcceptsOnlyNewerSequenceNumbersFromOneWriter) {
  SequenceGate gate;
  EXPECT_EQ(gate.Accept(5, Writer(1)), SampleFault::kNone);
  EXPECT_EQ(gate.Accept(5, Writer(1)), SampleFault::kStaleSequence);  // repeated
  EXPECT_EQ(gate.Accept(3, Writer(1)), SampleFault::kStaleSequence);  // stale
  EXPECT_EQ(gate.Accept(9, Writer(1)), SampleFault::kNone);           // gaps are fine
  EXPECT_EQ(gate.last(), 9U);
}

TEST(SequenceGateTest, ARestartedWriterReArmsTheGate) {
  SequenceGate gate;
  EXPECT_EQ(gate.Accept(1000, Writer(1)), SampleFault::kNone);
  // GIVEN a new writer (a restarted peer) WHEN it starts again at 1 THEN it is accepted.
  EXPECT_EQ(gate.Accept(1, Writer(2)), SampleFault::kNone);
  EXPECT_EQ(gate.Accept(1, Writer(2)), SampleFault::kStaleSequence);
}

TEST(SequenceGateTest, AnotherWritersSamplesInBetweenDoNotReArmAWriterSeenBefore) {
  // Issue #14's third probe: repeated and stale seqs from a second writer, alternating with the
  // owner's samples, re-armed the gate at every change of writer and were used. Now each
  // writer is held to its own sequence. (A second writer's *increasing* stream is not the
  // gate's to judge: exclusive ownership uses one writer per stream, and DDS Security keeps
  // strangers out.)
  SequenceGate gate;
  std::uint64_t stale_accepted = 0;
  ASSERT_EQ(gate.Accept(1000, Writer(2)), SampleFault::kNone);  // the second writer's first
  for (std::uint64_t seq = 1; seq <= 100; ++seq) {
    ASSERT_EQ(gate.Accept(seq, Writer(1)), SampleFault::kNone);  // the owner's stream
    if (gate.Accept(1000, Writer(2)) == SampleFault::kNone) ++stale_accepted;        // repeated
    if (gate.Accept(1000 - seq, Writer(2)) == SampleFault::kNone) ++stale_accepted;  // stale
  }
  EXPECT_EQ(stale_accepted, 0U);
  // AND the owner's own repeat is still stale.
  EXPECT_EQ(gate.Accept(100, Writer(1)), SampleFault::kStaleSequence);
}

TEST(SequenceGateTest, RemembersTheLastFewWritersAndForgetsTheLongestUnused) {
  SequenceGate gate;
  constexpr auto kAll = static_cast<std::uint8_t>(SequenceGate::kWriters);
  for (std::uint8_t w = 1; w <= kAll; ++w) ASSERT_EQ(gate.Accept(10, Writer(w)), SampleFault::kNone);
  for (std::uint8_t w = 1; w <= kAll; ++w) {
    EXPECT_EQ(gate.Accept(10, Writer(w)), SampleFault::kStaleSequence) << "writer " << int{w};
  }
  // GIVEN one writer more WHEN it arrives THEN it takes the longest unused entry (writer 1's).
  ASSERT_EQ(gate.Accept(3, Writer(99)), SampleFault::kNone);
  EXPECT_EQ(gate.Accept(3, Writer(99)), SampleFault::kStaleSequence);
  EXPECT_EQ(gate.Accept(1, Writer(1)), SampleFault::kNone);  // forgotten: starts again
  EXPECT_EQ(gate.Accept(10, Writer(4)), SampleFault::kStaleSequence);  // still remembered
}

TEST(SequenceGateTest, SequenceZeroIsNeverValid) {
  SequenceGate gate;
  EXPECT_EQ(gate.Accept(0, Writer(1)), SampleFault::kStaleSequence);
}

TEST(FaultCountersTest, CountsPerReasonAndInTotal) {
  FaultCounters f("adcs/attitude");
  f.Count(SampleFault::kNonFinite);
  f.Count(SampleFault::kNonFinite);
  f.Count(SampleFault::kWrongSatellite);
  EXPECT_EQ(f.count(SampleFault::kNonFinite), 2U);
  EXPECT_EQ(f.count(SampleFault::kStaleSequence), 0U);
  EXPECT_EQ(f.total(), 3U);
  EXPECT_EQ(Describe(SampleFault::kNotUnitQuaternion), "quaternion far from unit norm");
}

}  // namespace
}  // namespace adcs::dds
