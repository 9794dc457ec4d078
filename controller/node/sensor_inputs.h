#pragma once
/// @file
/// The controller's inputs in realtime: readers of attitude, body rate and wheel telemetry
/// whose listener threads validate each sample (adcs/dds/sample_check.h) and store the
/// accepted ones in lock-free latest-value slots that the control loop reads without waiting.
/// (Lockstep reads one sensor-set sample instead: lockstep_input.h.)

#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/latest_slot.h"
#include "adcs/dds/sample_check.h"
#include "adcs/idl/topics.h"

namespace adcs::controller {

/// One accepted sample as the loop sees it: source stamp, local receive time, values.
template <std::size_t N>
struct Measured {
  std::uint64_t seq{0};
  std::int64_t source_mono_ns{0};
  std::int64_t source_real_ns{0};
  /// CLOCK_MONOTONIC here when the sample was accepted [ns].
  std::int64_t rx_mono_ns{0};
  /// q_IB scalar last (N = 4), w_IB_B [rad/s] or wheel momenta h_w_B [N m s] (N = 3).
  std::array<double, N> values{};
};
using MeasuredAttitude = Measured<4>;
using MeasuredRate = Measured<3>;
using MeasuredWheels = Measured<3>;

/// The Measured view of sample `s` (any topic with a SourceStamp) received at rx_ns.
template <std::size_t N, typename Sample>
Measured<N> MeasuredOf(const Sample& s, std::int64_t rx_ns, const std::array<double, N>& values) {
  return {s.stamp().seq(), s.stamp().mono_ns(), s.stamp().real_ns(), rx_ns, values};
}

class SensorInputs {
 public:
  /// Readers with the rt_sensor_reader profile of deploy/qos/adcs_qos.xml.
  SensorInputs(dds::Participant& participant, std::uint32_t satellite_id);

  const dds::LatestSlot<MeasuredAttitude>& attitude() const { return attitude_; }
  const dds::LatestSlot<MeasuredRate>& rate() const { return rate_; }
  const dds::LatestSlot<MeasuredWheels>& wheels() const { return wheels_; }

  /// True when each of the three topics has matched at least one writer.
  bool AllMatched() const;
  /// "attitude 1, body rate 0, wheel telemetry 1" (for the discovery-timeout message).
  std::string MatchSummary() const;
  /// Requested-deadline misses over the three topics.
  std::uint64_t deadline_misses() const;
  /// The smallest requested deadline of the three readers [ns]: older data is stale.
  std::int64_t deadline_ns() const { return deadline_ns_; }

  /// The rejection counters, each with its key in the controller's stats JSON.
  std::array<std::pair<const char*, dds::FaultCounters*>, 3> fault_counters() {
    return {{{"attitude", &attitude_faults_}, {"body_rate", &rate_faults_},
             {"wheel_telemetry", &wheel_faults_}}};
  }

 private:
  std::uint32_t satellite_id_;
  dds::LatestSlot<MeasuredAttitude> attitude_;
  dds::LatestSlot<MeasuredRate> rate_;
  dds::LatestSlot<MeasuredWheels> wheels_;
  dds::FaultCounters attitude_faults_{idl::kAttitudeTopic};
  dds::FaultCounters rate_faults_{idl::kBodyRateTopic};
  dds::FaultCounters wheel_faults_{idl::kWheelTelemetryTopic};
  dds::SequenceGate attitude_gate_;
  dds::SequenceGate rate_gate_;
  dds::SequenceGate wheel_gate_;
  dds::Reader<adcs::msg::AttitudePubSubType> attitude_reader_;
  dds::Reader<adcs::msg::BodyRatePubSubType> rate_reader_;
  dds::Reader<adcs::msg::WheelTelemetryPubSubType> wheel_reader_;
  std::int64_t deadline_ns_{0};
};

}  // namespace adcs::controller
