#pragma once
/// @file
/// The monitor's summary as JSON (written on exit as monitor_summary.json) and the rows of its
/// CSV logs. Times in the JSON are [ns] unless a key says otherwise (`_hz`, `_fraction`).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <string>

#include "adcs/monitor/monitor_stats.h"

namespace adcs::monitor {

/// What the statistics do not know: the reader side's counters.
struct ReaderCounters {
  /// Requested-deadline misses during the 1 s ticks through which a writer stayed matched
  /// (the runner's count; a writer that left does not keep adding misses).
  std::array<std::uint64_t, kTopicCount> deadline_misses{};
  /// Every miss Fast DDS reported, also after the writers left.
  std::array<std::uint64_t, kTopicCount> deadline_misses_total{};
  std::array<int, kTopicCount> matched{};
  std::uint64_t ring_dropped{0};
};

nlohmann::json ToJson(const Distribution& d);
/// The whole summary: per topic, per process, end to end, and the run's settings.
nlohmann::json SummaryJson(const MonitorStats& stats, const ReaderCounters& readers,
                           double duration_s);

/// monitor_histograms.csv: one row per non-empty bucket of every histogram:
/// `metric,lower_ns,upper_ns,count` (the overflow bucket as lower = kMaxTrackedNs + 1, upper -1).
void WriteHistogramsCsv(const MonitorStats& stats, const std::string& path);
/// monitor_raw.csv: the raw samples kept (`topic,seq,rx_mono_ns,age_ns,interarrival_ns`).
void WriteRawCsv(const MonitorStats& stats, const std::string& path);

/// monitor_topics.csv, one row per topic per second (the live summary's numbers).
const char* TopicsCsvHeader();
void WriteTopicsCsvRows(std::FILE* file, double t_s, const MonitorStats& stats,
                        const ReaderCounters& readers,
                        const std::array<double, kStreamCount>& window_rates_hz);
/// One row of monitor_topics.csv (percentiles of `age` and `jitter`).
void WriteTopicsCsvRow(std::FILE* file, double t_s, Topic topic, std::uint64_t received,
                       std::uint64_t lost, std::uint64_t deadline_misses, double window_rate_hz,
                       const LogHistogram& age, const LogHistogram& jitter);
/// monitor_loop_timing.csv, one row per LoopTiming sample.
const char* LoopTimingCsvHeader();
void WriteLoopTimingCsvRow(std::FILE* file, double t_s, const LoopTimingEvent& e);

}  // namespace adcs::monitor
