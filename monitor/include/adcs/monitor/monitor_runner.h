#pragma once
/// @file
/// The monitor's statistics thread: drains the node's rings every few milliseconds into the
/// statistics, refreshes the live summary and the per-second CSV rows once a second, and on
/// stop writes monitor_summary.json, monitor_histograms.csv and (with a raw limit)
/// monitor_raw.csv into the output folder. Watching satellites 1..N, those go into
/// satellite-K/ for each satellite K, and the top folder gets monitor_satellites.csv (one row
/// per satellite plus the totals), a summary of the satellites and the totals-only
/// monitor_topics.csv.

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "adcs/monitor/constellation_stats.h"
#include "adcs/monitor/monitor_node.h"
#include "adcs/monitor/monitor_stats.h"
#include "adcs/monitor/report_json.h"

namespace adcs::monitor {

/// How the live summary is shown.
enum class ScreenMode : std::uint8_t { kAuto, kAnsi, kPlain, kQuiet };

struct RunnerOptions {
  /// Folder for the JSON and CSV files (created when missing).
  std::string out_dir{"."};
  /// 0 = until stop is requested [s].
  double duration_s{0.0};
  ScreenMode screen{ScreenMode::kAuto};
  /// How often the rings are drained [ms].
  int drain_period_ms{2};
};

/// Moves every waiting event from the node's rings into stats; each LoopTiming event also
/// becomes a row of `timing_csv` when it is not null (t_s relative to start_mono_ns).
/// Returns the number of events consumed.
std::size_t Drain(MonitorNode& node, MonitorStats& stats, std::FILE* timing_csv,
                  std::int64_t start_mono_ns);

/// The same for satellites 1..N: each event to its satellite's statistics; a LoopTiming event
/// of satellite K also becomes a row of timing_csv[K - 1] when that is not null (timing_csv
/// empty: none). Never allocates.
std::size_t Drain(MonitorNode& node, ConstellationStats& stats,
                  const std::vector<std::FILE*>& timing_csv, std::int64_t start_mono_ns);

/// The reader counters of the node, for reports (deadline_misses = deadline_misses_total).
ReaderCounters CountersOf(const MonitorNode& node);
/// Satellite `id`'s: its own deadline misses on the four streams (a node of satellites 1..N);
/// loop timing, matched writers and ring drops are the node's, for all satellites.
ReaderCounters CountersOf(const MonitorNode& node, std::uint32_t id);

/// Keeps the deadline misses that happened while a writer was matched: each tick adds the
/// misses since the previous tick when the topic's reader still has a matched writer.
class MatchedDeadlineMisses {
 public:
  /// Call once a second with the node's raw counters; returns them with deadline_misses set
  /// to the matched-only counts.
  ReaderCounters Update(ReaderCounters raw) noexcept;

 private:
  std::array<std::uint64_t, kTopicCount> last_total_{};
  std::array<std::uint64_t, kTopicCount> matched_{};
};

class MonitorRunner {
 public:
  /// Opens the CSV logs in out_dir. Throws std::runtime_error when a file cannot be opened.
  MonitorRunner(MonitorNode& node, const MonitorStatsOptions& stats, const RunnerOptions& options);
  /// Watching satellites 1..satellites (the node's options.satellites, 1..64): also opens
  /// satellite-K/monitor_loop_timing.csv for each K.
  MonitorRunner(MonitorNode& node, const MonitorStatsOptions& stats, std::uint32_t satellites,
                const RunnerOptions& options);
  ~MonitorRunner();
  MonitorRunner(const MonitorRunner&) = delete;
  MonitorRunner& operator=(const MonitorRunner&) = delete;

  /// Runs until `stop` is set or the duration passed; then writes the summary files. Returns
  /// the summary JSON written.
  nlohmann::json Run(const std::atomic<bool>& stop);

  /// One satellite's statistics (the single-satellite runner's).
  const MonitorStats& stats() const noexcept { return stats_; }
  /// Satellites 1..N (null for the single-satellite runner).
  const ConstellationStats* constellation() const noexcept { return constellation_.get(); }

 private:
  void Tick(std::int64_t now_ns);
  void TickSatellites(std::int64_t now_ns);
  std::size_t DrainAll();
  nlohmann::json WriteSatellites(double duration_s);

  MonitorNode& node_;
  MonitorStats stats_;
  RunnerOptions options_;
  bool ansi_{false};
  std::FILE* topics_csv_{nullptr};
  std::FILE* timing_csv_{nullptr};
  std::int64_t start_ns_{0};
  MatchedDeadlineMisses misses_;
  // Satellites 1..N: their statistics, loop-timing logs and matched-only misses; scratch
  // histograms for the totals (allocated here, reused every tick).
  std::unique_ptr<ConstellationStats> constellation_;
  std::vector<std::FILE*> satellite_timing_csv_;
  std::vector<MatchedDeadlineMisses> satellite_misses_;
  std::unique_ptr<std::array<LogHistogram, 4>> scratch_;
};

}  // namespace adcs::monitor
