#pragma once
/// @file
/// The rig's topic names and the names of the QoS profiles (deploy/qos/adcs_qos.xml,
/// monitor/qos/monitor_qos.xml): plain constants, no generated types, so code without DDS (the
/// monitor's statistics) can name topics too. adcs/idl/topics.h adds the generated types.
/// Topic names, types, units, frames and rates are documented in idl/TOPICS.md; QoS itself
/// lives only in the XML files.

#include <array>
#include <cstdint>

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
/// adcs::msg::WheelTelemetry, wheel_bridge → plant_sim --wheel-source bus: the wheels as
/// measured on the CAN bus (the plant keeps publishing kWheelTelemetryTopic).
inline constexpr const char* kMeasuredWheelTelemetryTopic = "adcs/wheel_telemetry_bus";
/// adcs::msg::LoopTiming, every periodic process → monitor, about 1 Hz.
inline constexpr const char* kLoopTimingTopic = "adcs/loop_timing";

/// adcs::msg::CommandReceipt, plant_sim → monitor: for each torque command the plant used, the
/// four instants of its round trip (sensor sample, its arrival at the controller, the command,
/// its arrival at the plant), at the control rate. Not in kObservedTopics: the monitor reads it
/// for the loop's clocks (monitor/README.md).
inline constexpr const char* kCommandReceiptTopic = "adcs/command_receipt";
/// A topic an observer follows: its name, and the short label of tables and file columns.
struct ObservedTopic {
  const char* name;
  const char* label;
};
/// The topics the monitor follows, in display order (its Topic enum indexes this list; the
/// wheel telemetry may be read from kMeasuredWheelTelemetryTopic instead, under the same label).
inline constexpr std::array<ObservedTopic, 5> kObservedTopics{{{kAttitudeTopic, "attitude"},
                                                               {kBodyRateTopic, "body_rate"},
                                                               {kWheelTorqueCommandTopic, "torque_cmd"},
                                                               {kWheelTelemetryTopic, "wheel_tlm"},
                                                               {kLoopTimingTopic, "loop_timing"}}};

/// Profile names in deploy/qos/adcs_qos.xml.
namespace qos {
/// Participants: UDPv4 on loopback only (the default), shared memory, UDPv4 on any interface.
inline constexpr const char* kUdpLoopback = "adcs_udp_loopback";
inline constexpr const char* kShm = "adcs_shm";
inline constexpr const char* kUdp = "adcs_udp";
/// Realtime sensor topics (attitude, body rate, wheel telemetry) and the torque command.
inline constexpr const char* kRtSensorWriter = "rt_sensor_writer";
inline constexpr const char* kRtSensorReader = "rt_sensor_reader";
inline constexpr const char* kRtCommandWriter = "rt_command_writer";
inline constexpr const char* kRtCommandReader = "rt_command_reader";
/// Every lockstep topic.
inline constexpr const char* kLockstepWriter = "lockstep_writer";
inline constexpr const char* kLockstepReader = "lockstep_reader";
/// adcs/loop_timing.
inline constexpr const char* kTimingWriter = "timing_writer";
inline constexpr const char* kTimingReader = "timing_reader";

/// The endpoint profiles of the control loop's topics: each deadline must be at least two
/// control periods (dds::CheckDeadlines; a deadline close to the period misses spuriously).
inline constexpr std::array<const char*, 6> kControlLoopProfiles{
    kRtSensorWriter, kRtSensorReader, kRtCommandWriter, kRtCommandReader, kLockstepWriter,
    kLockstepReader};

/// Exclusive ownership of the real-time streams (deploy/qos/adcs_qos.xml): the profiles' writers
/// offer strength 10; a standby controller (controller --standby) offers less, so its commands
/// are used only while the primary's are missing.
inline constexpr std::uint32_t kStandbyOwnershipStrength = 5;

/// The monitor's own readers, in monitor/qos/monitor_qos.xml: the four sample streams in
/// realtime or lockstep (each deadline at least two periods, like the loop's), and loop timing.
inline constexpr const char* kMonitorRealtimeReader = "monitor_realtime_reader";
inline constexpr const char* kMonitorLockstepReader = "monitor_lockstep_reader";
inline constexpr const char* kMonitorTimingReader = "monitor_timing_reader";
inline constexpr std::array<const char*, 2> kMonitorStreamProfiles{kMonitorRealtimeReader,
                                                                   kMonitorLockstepReader};
/// The recorder's readers (monitor/recorder), in monitor/qos/monitor_qos.xml: best effort,
/// keep last, no deadline; realtime EXCLUSIVE as the rig's streams, lockstep and loop timing
/// SHARED (the ownership kinds must match the writers').
inline constexpr const char* kRecorderRealtimeReader = "recorder_realtime_reader";
inline constexpr const char* kRecorderLockstepReader = "recorder_lockstep_reader";
inline constexpr const char* kRecorderTimingReader = "recorder_timing_reader";
}  // namespace qos

/// The default satellite id (the @key of every sample).
inline constexpr std::uint32_t kDefaultSatelliteId = 1;

}  // namespace adcs::idl
