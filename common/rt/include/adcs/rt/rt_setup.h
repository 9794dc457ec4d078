#pragma once
/// @file
/// Real-time set-up of the calling thread: mlockall, optional CPU affinity, SCHED_FIFO. Each
/// step that the system refuses warns once with a sentence saying what to fix, and the process
/// carries on (a development laptop still runs); with require_rt the refusal is fatal.

#include <string>

namespace adcs::rt {

/// What the loop thread asks for.
struct RtOptions {
  /// SCHED_FIFO priority 1..99. 80: above the kernel's default IRQ threads (50), below the
  /// watchdog/migration threads (99), as cyclictest runs are usually set up. 0 = SCHED_OTHER.
  int fifo_priority{80};
  /// CPU to pin the loop thread to; -1 = no pinning.
  int cpu{-1};
  /// Lock all current and future pages in RAM (no page faults in the loop).
  bool lock_memory{true};
  /// Throw instead of warning when any of the above is refused.
  bool require_rt{false};
};

/// What was actually obtained (goes into the run manifest and LoopTiming).
struct RtReport {
  bool memory_locked{false};
  int cpu{-1};
  /// SCHED_* value actually in force on the thread (SCHED_OTHER = 0, SCHED_FIFO = 1).
  int policy{0};
  int priority{0};
  /// "SCHED_FIFO 80" / "SCHED_OTHER 0".
  std::string Describe() const;
};

/// Applies options to the calling thread. Warns once per refused step (spdlog) and returns
/// what it got. Throws std::runtime_error naming the step and strerror when require_rt is set
/// and a step is refused.
RtReport ApplyRt(const RtOptions& options);

/// Only mlockall(MCL_CURRENT | MCL_FUTURE), same warn/throw rules; true when locked. Call it
/// once per process, before the loop thread starts.
bool LockMemory(bool require_rt);

}  // namespace adcs::rt
