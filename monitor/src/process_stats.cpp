#include "adcs/monitor/process_stats.h"

#include <cstring>

namespace adcs::monitor {

void ProcessStats::Observe(const LoopTimingEvent& e, AgeClock clock) noexcept {
  const char* name = e.process.data();
  std::size_t i = 0;
  while (i < used_ && std::strcmp(processes_[i].last.process.data(), name) != 0) ++i;
  if (i == used_) {
    if (used_ == kMaxProcesses) {
      ++ignored_;
      return;
    }
    ++used_;
    // The one allocation per process (its name), once, on the statistics thread.
    try {
      processes_[i].process = name;
    } catch (...) {
      processes_[i].process.clear();
    }
  }
  ProcessTiming& p = processes_[i];
  const SequenceTracker::Verdict verdict = p.sequence.Observe(e.sample.seq);
  if (verdict == SequenceTracker::Verdict::kInvalid ||
      verdict == SequenceTracker::Verdict::kDuplicateOrOld) {
    return;
  }
  p.age.Record(clock == AgeClock::kMonotonic ? e.sample.rx_mono_ns - e.sample.src_mono_ns
                                             : e.sample.rx_real_ns - e.sample.src_real_ns);
  const bool window_had_cycles = p.samples == 0 ? e.cycles > 0 : e.cycles != p.last.cycles;
  p.last = e;
  ++p.samples;
  if (!window_had_cycles) return;  // an empty window's zeros are not latencies
  p.wake_p50.Record(e.wake_p50_ns);
  p.wake_p99.Record(e.wake_p99_ns);
  p.wake_max.Record(e.wake_max_ns);
  p.exec_p50.Record(e.exec_p50_ns);
  p.exec_p99.Record(e.exec_p99_ns);
  p.exec_max.Record(e.exec_max_ns);
}

}  // namespace adcs::monitor
