#pragma once
/// @file
/// The controller's inputs in realtime: attitude, body rate and wheel telemetry, each admitted
/// at the boundary (adcs/dds/input.h) into a lock-free latest-value slot that the control loop
/// reads without waiting.
/// (Lockstep reads one sensor-set sample instead: lockstep_input.h.)

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include "adcs/dds/input.h"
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

/// Each sensor topic's sample as the loop sees it (a reader's OnSample).
MeasuredAttitude AttitudeOf(const adcs::msg::Attitude& s, std::int64_t rx_ns);
MeasuredRate RateOf(const adcs::msg::BodyRate& s, std::int64_t rx_ns);
/// The three wheels' momenta h_w_B [N m s].
MeasuredWheels WheelsOf(const adcs::msg::WheelTelemetry& s, std::int64_t rx_ns);

class SensorInputs {
 public:
  /// Readers with the rt_sensor_reader profile of deploy/qos/adcs_qos.xml.
  SensorInputs(dds::Participant& participant, std::uint32_t satellite_id);

  const dds::LatestSlot<MeasuredAttitude>& attitude() const { return attitude_.latest(); }
  const dds::LatestSlot<MeasuredRate>& rate() const { return rate_.latest(); }
  const dds::LatestSlot<MeasuredWheels>& wheels() const { return wheels_.latest(); }

  /// True when each of the three topics has matched at least one writer.
  bool AllMatched() const;
  /// "attitude 1, body rate 0, wheel telemetry 1" (for the discovery-timeout message).
  std::string MatchSummary() const;
  /// Requested-deadline misses over the three topics.
  std::uint64_t deadline_misses() const;
  /// Other satellites' instances' misses, counted apart (dds::Input::foreign_deadline_misses).
  std::uint64_t foreign_deadline_misses() const;
  /// The smallest requested deadline of the three readers [ns]: older data is stale.
  std::int64_t deadline_ns() const;
  /// Ownership handovers over the three topics (dds::Input::handovers).
  std::uint64_t handovers() const {
    return attitude_.handovers() + rate_.handovers() + wheels_.handovers();
  }
  /// The most writers any of the three topics matched (a second one is ignored).
  int writers_matched_total() const {
    return std::max({attitude_.writers_matched_total(), rate_.writers_matched_total(),
                     wheels_.writers_matched_total()});
  }
  /// dds::Input::ReportChanges of each topic (the supervision thread, once a second).
  void ReportChanges() {
    attitude_.ReportChanges();
    rate_.ReportChanges();
    wheels_.ReportChanges();
  }

  /// The rejection counters, each with its key in the controller's stats JSON.
  std::array<std::pair<const char*, dds::FaultCounters*>, 3> fault_counters() {
    return {{{"attitude", &attitude_.faults()}, {"body_rate", &rate_.faults()},
             {"wheel_telemetry", &wheels_.faults()}}};
  }

 private:
  dds::Input<adcs::msg::AttitudePubSubType, MeasuredAttitude> attitude_;
  dds::Input<adcs::msg::BodyRatePubSubType, MeasuredRate> rate_;
  dds::Input<adcs::msg::WheelTelemetryPubSubType, MeasuredWheels> wheels_;
};

}  // namespace adcs::controller
