#pragma once
/// @file
/// Per-process loop timing from the adcs/loop_timing topic (one sample about once a second per
/// periodic process, each summarising the cycles since the previous one). Bounded: at most
/// kMaxProcesses processes are tracked (more are counted and ignored), and each keeps only
/// histograms of its window values.
///
/// What the run-wide numbers mean: cycles, overruns and deadline misses are the process's own
/// totals (from its newest sample); wake-up latency and execution time `max` is the exact
/// maximum over all windows; `p99 (worst window)` is the largest per-window p99, and the p50 is
/// the median over windows of the per-window p50 (the per-cycle values never leave the process).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "adcs/monitor/events.h"
#include "adcs/monitor/log_histogram.h"
#include "adcs/monitor/sequence_tracker.h"
#include "adcs/monitor/topic_stats.h"

namespace adcs::monitor {

struct ProcessTiming {
  std::string process;
  LoopTimingEvent last{};
  std::uint64_t samples{0};
  /// This process's LoopTiming sequence (lost timing samples) and their age [ns].
  SequenceTracker sequence;
  LogHistogram age;
  /// Histograms over windows of the per-window p50/p99/max [ns].
  LogHistogram wake_p50;
  LogHistogram wake_p99;
  LogHistogram wake_max;
  LogHistogram exec_p50;
  LogHistogram exec_p99;
  LogHistogram exec_max;
};

class ProcessStats {
 public:
  static constexpr std::size_t kMaxProcesses = 8;

  void Observe(const LoopTimingEvent& event, AgeClock clock) noexcept;

  std::size_t size() const noexcept { return used_; }
  const ProcessTiming& at(std::size_t i) const noexcept { return processes_[i]; }
  /// LoopTiming samples of processes beyond kMaxProcesses (ignored).
  std::uint64_t ignored() const noexcept { return ignored_; }

 private:
  std::array<ProcessTiming, kMaxProcesses> processes_{};
  std::size_t used_{0};
  std::uint64_t ignored_{0};
};

}  // namespace adcs::monitor
