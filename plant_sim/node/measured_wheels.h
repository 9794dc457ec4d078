#pragma once
/// @file
/// The plant's measured-wheel input (plant_sim --wheel-source bus): the wheel telemetry that
/// wheel_bridge publishes from the wheels on the CAN bus, admitted like every input
/// (adcs/dds/input.h). A sample in which any wheel reports WHEEL_FAULT_TIMEOUT (the bridge lost
/// that wheel's telemetry, or the bus) is kept but marked unusable: the loop fails safe.

#include <array>
#include <cstdint>

#include "adcs/dds/handover_slot.h"
#include "adcs/dds/input.h"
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

MeasuredWheels MeasuredWheelsOf(const adcs::msg::WheelTelemetry& s, std::int64_t rx_mono_ns) noexcept;

/// rt_sensor_reader (realtime) or lockstep_reader; a lockstep step waits on its slot.
using WheelInput = dds::Input<adcs::msg::WheelTelemetryPubSubType, MeasuredWheels,
                              dds::HandoverSlot<MeasuredWheels>>;

}  // namespace adcs::plant_node
