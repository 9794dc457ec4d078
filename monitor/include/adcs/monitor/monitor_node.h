#pragma once
/// @file
/// The monitor's DDS side: its own participant and one best-effort reader per rig topic
/// (profiles in monitor/qos/monitor_qos.xml). Each reader's listener thread only copies the
/// sample's stamps into a SampleEvent and pushes it into that topic's SPSC ring (full ring:
/// dropped and counted); all statistics run on the consumer's thread. Nothing here can make
/// a writer wait.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "adcs/dds/endpoints.h"
#include "adcs/idl/topics.h"
#include "adcs/monitor/events.h"
#include "adcs/rt/spsc_ring.h"

namespace adcs::monitor {

struct MonitorNodeOptions {
  /// An observer of every satellite: in EverySatellitePartition(), whatever it watches.
  dds::ParticipantOptions participant{0, idl::qos::kUdpLoopback, "monitor", 0, {},
                                      dds::EverySatellitePartition()};
  /// Reader profile of the four periodic topics: monitor_realtime_reader or
  /// monitor_lockstep_reader (the loop-timing topic always uses monitor_timing_reader).
  std::string stream_profile{idl::qos::kMonitorRealtimeReader};
  /// The wheel telemetry topic watched: adcs/wheel_telemetry, or adcs/wheel_telemetry_bus for the
  /// wheels measured on the CAN bus (idl/TOPICS.md), where the end-to-end chain through CAN and
  /// the bus state are reported.
  std::string wheel_telemetry_topic{idl::kWheelTelemetryTopic};
  /// The satellite watched: the periodic topics' deadline misses count only for its instance
  /// (another satellite's samples are still received, and counted as wrong_satellite).
  std::uint32_t satellite_id{1};
  /// 0: watch satellite_id alone. N (1..64): watch satellites 1..N, each one's deadline misses
  /// of the four periodic topics counted apart (satellite_deadline_misses).
  std::uint32_t satellites{0};
};

class MonitorNode {
 public:
  /// 4 s of samples at 1 kHz; the consumer drains every few ms.
  static constexpr std::size_t kRingCapacity = 4096;
  using SampleRing = rt::SpscRing<SampleEvent, kRingCapacity>;
  using TimingRing = rt::SpscRing<LoopTimingEvent, 256>;
  using ReceiptRing = rt::SpscRing<ReceiptEvent, kRingCapacity>;

  /// Both QoS files must already be loaded. Throws std::runtime_error naming the failing step.
  explicit MonitorNode(const MonitorNodeOptions& options);
  ~MonitorNode();
  MonitorNode(const MonitorNode&) = delete;
  MonitorNode& operator=(const MonitorNode&) = delete;

  /// Consumer ends (one thread only). kLoopTiming has no sample ring: use timing_ring().
  SampleRing& ring(Topic topic) noexcept { return *rings_[static_cast<std::size_t>(topic)]; }
  TimingRing& timing_ring() noexcept { return *timing_ring_; }
  /// The plant's command receipts (adcs/command_receipt).
  ReceiptRing& receipt_ring() noexcept { return *receipt_ring_; }

  /// Requested-deadline misses so far on a topic's reader, with or without a writer matched
  /// (MatchedDeadlineMisses keeps those during which a writer stayed matched).
  std::uint64_t deadline_misses(Topic topic) const noexcept;
  /// Requested-deadline misses of satellite `id` on one of the four streams, with or without a
  /// writer matched (a node of options.satellites > 0; 0 otherwise).
  std::uint64_t satellite_deadline_misses(Topic topic, std::uint32_t id) const noexcept;
  /// Writers matched on a topic's reader.
  int matched(Topic topic) const noexcept;
  /// Samples dropped because a ring was full (the consumer was behind).
  std::uint64_t ring_dropped() const noexcept;

 private:
  struct Readers;
  std::array<std::unique_ptr<SampleRing>, kStreamCount> rings_;
  std::unique_ptr<TimingRing> timing_ring_;
  std::unique_ptr<ReceiptRing> receipt_ring_;
  dds::Participant participant_;
  std::unique_ptr<Readers> readers_;
};

/// The monitor's QoS file: monitor/qos/monitor_qos.xml found by walking up from the executable
/// (like dds::ResolveQosFile), unless `option` is set. Throws when not found.
std::string ResolveMonitorQosFile(const std::string& option);

}  // namespace adcs::monitor
