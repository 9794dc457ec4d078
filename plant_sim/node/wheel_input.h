#pragma once
/// @file
/// The plant's measured-wheel input (plant_sim --wheel-source bus): the reader of the wheel
/// telemetry that wheel_bridge publishes from the wheels on the CAN bus. Its listener validates
/// each sample (satellite, NaN/Inf, sequence per writer) and keeps the newest in a lock-free slot
/// for the realtime loop. A sample in which any wheel reports WHEEL_FAULT_TIMEOUT (the bridge
/// lost that wheel's telemetry, or the bus) is kept but marked unusable: the loop fails safe.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/handover_slot.h"
#include "adcs/dds/sample_check.h"
#include "adcs/idl/topics.h"

namespace adcs::plant_node {

/// One accepted measurement of the three wheels (wheel k about body axis k).
struct MeasuredWheels {
  /// CLOCK_MONOTONIC here when it was accepted [ns].
  std::int64_t rx_mono_ns{0};
  /// Torque each motor applies to its rotor, ḣ_w [N m]; the body feels −ḣ_w.
  std::array<double, 3> applied_torque_nm{};
  /// Rotor momentum h_w [N m s].
  std::array<double, 3> momentum_nms{};
  /// False when a wheel reported a telemetry timeout: do not apply.
  bool usable{false};
  /// seq of the torque command the wheels were applying (WheelTelemetry.answers); 0 = none.
  std::uint64_t answers_seq{0};
};

class WheelInput {
 public:
  /// @param reader_profile  rt_sensor_reader (realtime) or lockstep_reader.
  WheelInput(dds::Participant& participant, const std::string& topic,
             const std::string& reader_profile, std::uint32_t satellite_id);

  const dds::LatestSlot<MeasuredWheels>& latest() const { return slot_.latest(); }
  /// Lockstep: waits until a usable sample answering command `seq` arrived; nothing on
  /// timeout or stop.
  std::optional<MeasuredWheels> WaitForAnswer(std::uint64_t seq, std::chrono::milliseconds timeout,
                                              const std::atomic<bool>& stop);
  int matched() const { return reader_.matched(); }
  std::uint64_t deadline_misses() const { return reader_.deadline_misses(); }
  /// Data older than this is stale [ns] (the rt_sensor_reader deadline).
  std::int64_t deadline_ns() const { return reader_.deadline_ns(); }
  dds::FaultCounters& faults() { return faults_; }

 private:
  std::uint32_t satellite_id_;
  dds::HandoverSlot<MeasuredWheels> slot_;
  dds::FaultCounters faults_;
  dds::SequenceGate gate_;
  dds::Reader<adcs::msg::WheelTelemetryPubSubType> reader_;
};

}  // namespace adcs::plant_node
