#pragma once
/// @file
/// The monitor's statistics thread: drains the node's rings every few milliseconds into the
/// statistics, refreshes the live summary and the per-second CSV rows once a second, and on
/// stop writes monitor_summary.json, monitor_histograms.csv and (with a raw limit)
/// monitor_raw.csv into the output folder.

#include <atomic>
#include <cstdio>
#include <string>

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

/// The reader counters of the node, for reports (deadline_misses = deadline_misses_total).
ReaderCounters CountersOf(const MonitorNode& node);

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
  ~MonitorRunner();
  MonitorRunner(const MonitorRunner&) = delete;
  MonitorRunner& operator=(const MonitorRunner&) = delete;

  /// Runs until `stop` is set or the duration passed; then writes the summary files. Returns
  /// the summary JSON written.
  nlohmann::json Run(const std::atomic<bool>& stop);

  const MonitorStats& stats() const noexcept { return stats_; }

 private:
  void Tick(std::int64_t now_ns);

  MonitorNode& node_;
  MonitorStats stats_;
  RunnerOptions options_;
  bool ansi_{false};
  std::FILE* topics_csv_{nullptr};
  std::FILE* timing_csv_{nullptr};
  std::int64_t start_ns_{0};
  MatchedDeadlineMisses misses_;
};

}  // namespace adcs::monitor
