#pragma once
/// @file
/// Real-time set-up of the calling thread: mlockall, optional CPU affinity, SCHED_FIFO, timer
/// slack, and under SCHED_OTHER a short fair-scheduler slice. Each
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
  /// The thread's timer slack [ns] (prctl PR_SET_TIMERSLACK): how late the kernel may fire its
  /// sleep to batch timers. Linux gives every SCHED_OTHER thread 50 µs, which lands in every
  /// wake-up; SCHED_FIFO threads have none. 1 ns is the least; 0 restores the default.
  long timer_slack_ns{1};
  /// SCHED_OTHER only: the slice asked of the fair scheduler [ns] (sched_setattr
  /// sched_runtime; Linux ≥ 6.12's EEVDF honours it within 0.1..100 ms, older kernels ignore
  /// it; no privilege needed). A loop that runs ~35 µs a cycle then waits behind a CPU hog at
  /// wake-up several times as often as one that runs ~2 µs (cyclictest); a short slice gives it
  /// an early virtual deadline, so it preempts like the thin one. 0 = the kernel's default.
  std::int64_t fair_slice_ns{100'000};
};

/// What was actually obtained (goes into the run manifest and LoopTiming).
struct RtReport {
  bool memory_locked{false};
  int cpu{-1};
  /// SCHED_* value actually in force on the thread (SCHED_OTHER = 0, SCHED_FIFO = 1).
  int policy{0};
  int priority{0};
  /// Timer slack in force on the thread [ns] (the kernel ignores it under SCHED_FIFO).
  long timer_slack_ns{0};
  /// The thread's fair-scheduler slice [ns] as the kernel reports it (sched_getattr); 0 under
  /// SCHED_FIFO or where the kernel does not report one.
  std::int64_t fair_slice_ns{0};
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
