#pragma once
/// @file
/// What a DDS listener thread hands to the monitor's statistics thread for each sample: plain
/// values copied out of the sample (no strings, no allocation), through one SPSC ring per topic.

#include <array>
#include <cstdint>
#include <string_view>

#include "adcs/idl/names.h"

namespace adcs::monitor {

/// The monitored topics: an index into idl::kObservedTopics (names and labels live there).
enum class Topic : std::uint8_t { kAttitude, kBodyRate, kTorqueCommand, kWheelTelemetry, kLoopTiming, kCount };
inline constexpr std::size_t kTopicCount = static_cast<std::size_t>(Topic::kCount);
static_assert(kTopicCount == idl::kObservedTopics.size(), "one Topic per idl::kObservedTopics entry");

constexpr std::size_t Index(Topic topic) noexcept { return static_cast<std::size_t>(topic); }

/// The topic's name on the bus ("adcs/attitude", ...).
constexpr const char* TopicName(Topic topic) noexcept {
  return idl::kObservedTopics[static_cast<std::size_t>(topic)].name;
}
static_assert(std::string_view(TopicName(Topic::kAttitude)) == idl::kAttitudeTopic &&
              std::string_view(TopicName(Topic::kBodyRate)) == idl::kBodyRateTopic &&
              std::string_view(TopicName(Topic::kTorqueCommand)) == idl::kWheelTorqueCommandTopic &&
              std::string_view(TopicName(Topic::kWheelTelemetry)) == idl::kWheelTelemetryTopic &&
              std::string_view(TopicName(Topic::kLoopTiming)) == idl::kLoopTimingTopic,
              "Topic and idl::kObservedTopics are in the same order");
/// The four sample streams (every topic but loop timing, which is per process).
inline constexpr std::size_t kStreamCount = 4;
static_assert(kStreamCount == Index(Topic::kLoopTiming), "the streams are the topics before loop timing");

/// The topic's short name for tables and file columns ("attitude", ...).
const char* TopicLabel(Topic topic) noexcept;

/// One received sample of any topic. Times [ns]; mono = CLOCK_MONOTONIC, real = CLOCK_REALTIME.
struct SampleEvent {
  std::uint64_t seq{0};
  std::int64_t src_mono_ns{0};
  std::int64_t src_real_ns{0};
  /// When the monitor's listener took the sample.
  std::int64_t rx_mono_ns{0};
  std::int64_t rx_real_ns{0};
  std::uint32_t satellite_id{0};
  /// Which writer sent it (a hash of its GUID; 0 = unknown): sequences are per writer.
  std::uint64_t writer_id{0};
  /// Torque command: the stamp of the attitude sample it answers; wheel telemetry: the stamp of
  /// the torque command it answers (seq 0 = none).
  std::uint64_t answers_seq{0};
  std::int64_t answers_mono_ns{0};
  std::int64_t answers_real_ns{0};
  bool safe_mode{false};
  /// Wheel telemetry only: CLOCK_MONOTONIC when the bridge first wrote the answered command's
  /// CAN frames [ns] (0 = none / not via CAN).
  std::int64_t command_frame_tx_mono_ns{0};
  /// Wheel telemetry only: the bus as the bridge saw it (BusStateCode) and its totals.
  std::uint32_t bus_state{0};
  std::uint64_t bus_error_frames{0};
  std::uint64_t bus_off_episodes{0};
  std::uint64_t frames_dropped_on_write{0};
  std::uint64_t frames_rejected{0};
};

/// One received CommandReceipt (idl/command_receipt.idl): a round trip's four instants [ns].
struct ReceiptEvent {
  std::uint32_t satellite_id{0};
  std::uint64_t sensor_seq{0};        ///< the answered sensor sample (0: none)
  std::int64_t sensor_mono_ns{0};     ///< t1, plant
  std::int64_t sensor_real_ns{0};
  std::int64_t sensor_rx_mono_ns{0};  ///< t2, controller (0: unknown)
  std::int64_t command_mono_ns{0};    ///< t3, controller
  std::int64_t command_real_ns{0};
  std::int64_t receipt_mono_ns{0};    ///< t4, plant
  std::int64_t receipt_real_ns{0};
};

/// One received LoopTiming sample (the process name truncated to 32 characters).
struct LoopTimingEvent {
  SampleEvent sample{};
  std::array<char, 33> process{};
  std::int64_t period_ns{0};
  std::int32_t sched_policy{0};
  std::int32_t sched_priority{0};
  std::uint64_t cycles{0};
  std::uint64_t overruns{0};
  std::uint64_t deadline_misses{0};
  std::int64_t wake_p50_ns{0};
  std::int64_t wake_p99_ns{0};
  std::int64_t wake_max_ns{0};
  std::int64_t exec_p50_ns{0};
  std::int64_t exec_p99_ns{0};
  std::int64_t exec_max_ns{0};
};

}  // namespace adcs::monitor
