#pragma once
/// @file
/// Everything the monitor computes, owned by its one statistics thread: per-topic stream
/// statistics, per-process loop timing, the end-to-end chain and the wheel bus state. Fixed memory after
/// construction (streaming histograms; raw samples only up to raw_limit per topic).

#include <array>
#include <cstdint>

#include "adcs/monitor/bus_view.h"
#include "adcs/monitor/clock_plan.h"
#include "adcs/monitor/end_to_end.h"
#include "adcs/monitor/events.h"
#include "adcs/monitor/loop_clocks.h"
#include "adcs/monitor/process_stats.h"
#include "adcs/monitor/topic_stats.h"

namespace adcs::monitor {

struct MonitorStatsOptions {
  /// The rig's sensor/control rate [Hz] (the nominal period of the four streams' jitter).
  double rate_hz{100.0};
  /// Only samples of this satellite are observed; others are counted.
  std::uint32_t satellite_id{1};
  AgeClock age_clock{AgeClock::kMonotonic};
  /// Where each process runs (which stamps compare).
  ClockPlan clocks{};
  /// The wheel telemetry watched is the bridge's (the CAN wheels), not plant_sim's.
  bool bus_wheels{false};
  /// Raw samples kept per topic (0 = none).
  std::size_t raw_limit{0};
};

class MonitorStats {
 public:
  explicit MonitorStats(const MonitorStatsOptions& options);

  /// A sample of one of the four streams (kLoopTiming is ignored here: use the overload).
  void Observe(Topic topic, const SampleEvent& event) noexcept;
  void Observe(const LoopTimingEvent& event) noexcept;
  void Observe(const ReceiptEvent& event) noexcept;

  /// A stream's statistics; t must be one of the four streams (not kLoopTiming).
  const TopicStats& topic(Topic t) const noexcept { return topics_[static_cast<std::size_t>(t)]; }
  TopicStats& topic(Topic t) noexcept { return topics_[static_cast<std::size_t>(t)]; }
  const ProcessStats& processes() const noexcept { return processes_; }
  const EndToEnd& end_to_end() const noexcept { return end_to_end_; }
  const LoopClocks& loop_clocks() const noexcept { return loop_clocks_; }
  /// The wheel CAN bus as the wheel telemetry reports it.
  const BusView& bus() const noexcept { return bus_; }
  const MonitorStatsOptions& options() const noexcept { return options_; }
  /// Bytes held by all statistics: constant after construction.
  std::size_t MemoryBytes() const noexcept;
  /// The process that writes a topic's samples ("plant_sim", "controller", "wheel_bridge").
  const char* WriterOf(Topic t) const noexcept;
  /// Whether a one-way figure from process a's stamps to process b's reads as a latency:
  /// CLOCK_MONOTONIC ones on one host; with realtime, also across synchronised hosts.
  bool Comparable(const std::string& a, const std::string& b, bool realtime) const;
  /// LoopTiming samples of another satellite (ignored).
  std::uint64_t timing_wrong_satellite() const noexcept { return timing_wrong_satellite_; }

 private:
  MonitorStatsOptions options_;
  std::array<TopicStats, kStreamCount> topics_;
  ProcessStats processes_;
  EndToEnd end_to_end_;
  LoopClocks loop_clocks_;
  BusView bus_;
  std::uint64_t timing_wrong_satellite_{0};
};

}  // namespace adcs::monitor
