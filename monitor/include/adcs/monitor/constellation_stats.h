#pragma once
/// @file
/// The monitor of satellites 1..N on one domain: one MonitorStats per satellite, all allocated
/// at construction, and every event routed to its satellite's by satellite_id (an index, no
/// search, no allocation). A sample of an id outside 1..N is counted, per topic, and reaches no
/// satellite's statistics. The report side: one row per satellite plus the totals
/// (monitor_satellites.csv) and the summary JSON's `satellites` and `total`.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "adcs/monitor/monitor_stats.h"
#include "adcs/monitor/report_json.h"

namespace adcs::monitor {

class ConstellationStats {
 public:
  static constexpr std::uint32_t kMaxSatellites = 64;

  /// One MonitorStats per satellite 1..satellites, each with `options` and its own
  /// satellite_id. Throws std::invalid_argument unless 1 <= satellites <= kMaxSatellites.
  ConstellationStats(const MonitorStatsOptions& options, std::uint32_t satellites);

  /// Route one event to its satellite's statistics, or count it as outside 1..N.
  void Observe(Topic topic, const SampleEvent& event) noexcept;
  void Observe(const LoopTimingEvent& event) noexcept;
  void Observe(const ReceiptEvent& event) noexcept;

  std::uint32_t satellites() const noexcept { return static_cast<std::uint32_t>(stats_.size()); }
  /// Satellite `id`'s statistics, 1 <= id <= satellites().
  const MonitorStats& satellite(std::uint32_t id) const noexcept { return stats_[id - 1]; }
  MonitorStats& satellite(std::uint32_t id) noexcept { return stats_[id - 1]; }
  /// Samples of a stream whose satellite_id is outside 1..N.
  std::uint64_t outside(Topic topic) const noexcept { return outside_[Index(topic)]; }
  /// LoopTiming samples and command receipts of an id outside 1..N.
  std::uint64_t timing_outside() const noexcept { return timing_outside_; }
  std::uint64_t receipts_outside() const noexcept { return receipts_outside_; }
  /// Bytes held by all statistics: satellites() × MonitorStats::MemoryBytes() and this
  /// object's own; constant after construction.
  std::size_t MemoryBytes() const noexcept;

 private:
  bool Inside(std::uint32_t id) const noexcept { return id >= 1 && id <= stats_.size(); }
  std::vector<MonitorStats> stats_;
  std::array<std::uint64_t, kStreamCount> outside_{};
  std::uint64_t timing_outside_{0};
  std::uint64_t receipts_outside_{0};
};

/// One row of monitor_satellites.csv (monitor/README.md defines each column).
struct SatelliteRow {
  std::string satellite;  ///< "1".."N", or "total"
  struct Stream {
    std::uint64_t received{0};
    std::uint64_t lost{0};
    std::uint64_t before_first{0};
    std::uint64_t deadline_misses{0};
  };
  std::array<Stream, kStreamCount> streams{};
  std::uint64_t wrong_satellite{0};
  std::uint64_t safe_mode_commands{0};
  std::uint64_t unanswered_commands{0};
  std::uint64_t loop_overruns{0};
  std::uint64_t loop_deadline_misses{0};
  std::uint64_t receipts{0};
  /// Percentiles [ns]; empty when nothing was measured (`count` 0) or, for
  /// sensor_to_command, when plant_sim's and the controller's clocks do not compare (null).
  LogHistogram const* round_trip{nullptr};
  LogHistogram const* sensor_to_command{nullptr};
};

/// Satellite `id`'s row, with its reader counters (ReaderCounters of that satellite).
SatelliteRow RowOf(const ConstellationStats& stats, std::uint32_t id,
                   const ReaderCounters& readers);
/// The totals: each count summed over the rows, wrong_satellite = samples outside 1..N over the
/// four streams, and the percentiles of the merged histograms (`round_trip`,
/// `sensor_to_command`: scratch histograms the caller owns, overwritten).
SatelliteRow TotalOf(const ConstellationStats& stats, const std::vector<SatelliteRow>& rows,
                     LogHistogram& round_trip, LogHistogram& sensor_to_command);

const char* SatellitesCsvHeader();
void WriteSatelliteCsvRow(std::FILE* file, const SatelliteRow& row);
/// The row as JSON (the same keys as the CSV columns).
nlohmann::json ToJson(const SatelliteRow& row);

}  // namespace adcs::monitor
