#pragma once
/// @file
/// The rig's topic names and the one header that pulls in every generated type. Topic names,
/// types, units, frames and rates are documented in idl/TOPICS.md; QoS lives only in the
/// XML profile deploy/qos/adcs_qos.xml (profile names below).

#include <cstdint>
#include <string_view>

#include "adcs/idl/attitudePubSubTypes.h"
#include "adcs/idl/body_ratePubSubTypes.h"
#include "adcs/idl/loop_timingPubSubTypes.h"
#include "adcs/idl/sensor_setPubSubTypes.h"
#include "adcs/idl/wheel_telemetryPubSubTypes.h"
#include "adcs/idl/wheel_torque_commandPubSubTypes.h"

namespace adcs::idl {

/// adcs::msg::Attitude, plant_sim → controller, monitor. q_IB scalar last, at the sensor rate.
inline constexpr const char* kAttitudeTopic = "adcs/attitude";
/// adcs::msg::BodyRate, plant_sim → controller, monitor. w_IB_B [rad/s], at the sensor rate.
inline constexpr const char* kBodyRateTopic = "adcs/body_rate";
/// adcs::msg::SensorSet, plant_sim → controller in lockstep only: attitude, rate and wheel
/// momenta of one step in one sample (one delivery per step instead of three).
inline constexpr const char* kSensorSetTopic = "adcs/sensor_set";
/// adcs::msg::WheelTorqueCommand, controller → plant_sim, wheel_bridge. [N m] in B.
inline constexpr const char* kWheelTorqueCommandTopic = "adcs/wheel_torque_command";
/// adcs::msg::WheelTelemetry, plant_sim or wheel_bridge → controller, monitor.
inline constexpr const char* kWheelTelemetryTopic = "adcs/wheel_telemetry";
/// adcs::msg::LoopTiming, every periodic process → monitor, about 1 Hz.
inline constexpr const char* kLoopTimingTopic = "adcs/loop_timing";

/// The default satellite id (the @key of every sample).
inline constexpr std::uint32_t kDefaultSatelliteId = 1;

}  // namespace adcs::idl
