#pragma once
/// @file
/// Cycle timing as cyclictest defines it, and its statistics. The RT loop produces one
/// CycleRecord per cycle; a non-RT thread collects them here (this class allocates: never
/// use it on the RT thread).

#include <cstdint>
#include <vector>

namespace adcs::rt {

/// One cycle of a periodic loop.
struct CycleRecord {
  /// Time woken − intended wake-up time [ns] (≥ 0 but for clock granularity).
  std::int64_t wake_latency_ns{0};
  /// End of the cycle's work − time woken [ns].
  std::int64_t exec_ns{0};
  /// Whole periods skipped after this cycle because it ended past the next wake-up.
  std::uint32_t overruns{0};
};

/// Percentiles of one quantity [ns]. Zero when there were no samples.
struct Percentiles {
  std::int64_t last_ns{0};
  std::int64_t p50_ns{0};
  std::int64_t p99_ns{0};
  std::int64_t p999_ns{0};
  std::int64_t max_ns{0};
  std::uint64_t count{0};
};

/// Nearest-rank percentile (q in [0, 1]) of samples; sorts them. Zero for no samples.
std::int64_t Percentile(std::vector<std::int64_t>& samples, double q);

/// Percentiles of samples (sorted in place); last_ns is the value last added before sorting.
Percentiles Summarize(std::vector<std::int64_t>& samples);

/// Collects cycle records into a window (since the last report) and the whole run.
class TimingStats {
 public:
  explicit TimingStats(std::size_t expected_cycles = 0);

  void Add(const CycleRecord& record);

  struct Window {
    Percentiles wake_latency;
    Percentiles exec;
    std::uint64_t cycles{0};
    std::uint64_t overruns{0};
  };
  /// Statistics since the previous call; starts a new window.
  Window TakeWindow();
  /// Statistics over the whole run so far (cycles and overruns are run totals).
  Window Run() const;

 private:
  std::vector<std::int64_t> window_latency_;
  std::vector<std::int64_t> window_exec_;
  std::vector<std::int64_t> run_latency_;
  std::vector<std::int64_t> run_exec_;
  std::uint64_t window_overruns_{0};
  std::uint64_t run_overruns_{0};
};

}  // namespace adcs::rt
