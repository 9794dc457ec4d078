#pragma once
/// @file
/// An early wake-up for a periodic loop: another thread (a DDS listener) calls Notify() when
/// new input arrived; the loop thread, sleeping to its next absolute deadline, wakes at once,
/// handles the input, and sleeps on to the same deadline. A futex word, no lock: Notify() is
/// one atomic increment and one FUTEX_WAKE; the loop never blocks on the notifier.

#include <atomic>
#include <cstdint>

namespace adcs::rt {

class LoopWakeup {
 public:
  /// Wakes the waiter if it sleeps; otherwise its next wait returns at once. Any thread.
  void Notify() noexcept;

  /// The notification count (the value a waiter compares against).
  std::uint32_t count() const noexcept { return count_.load(std::memory_order_acquire); }

  /// Sleeps until count() != seen or CLOCK_MONOTONIC reaches deadline_ns (absolute); returns
  /// at once if count() != seen already. Spurious returns are possible: the caller re-checks.
  void WaitUntil(std::uint32_t seen, std::int64_t deadline_ns) const noexcept;

 private:
  std::atomic<std::uint32_t> count_{0};
};

}  // namespace adcs::rt
