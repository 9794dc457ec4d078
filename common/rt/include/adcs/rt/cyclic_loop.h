#pragma once
/// @file
/// The periodic RT loop every process shares (cyclictest's measurement, cactus-rt's shape).
/// The loop thread is created by Start(): it applies the RT options to itself (so DDS threads
/// created earlier by the caller keep SCHED_OTHER), then sleeps to absolute deadlines on
/// CLOCK_MONOTONIC and calls the body once per period. Late cycles skip whole periods, never
/// burst. Each cycle's timing leaves through a lock-free ring that a non-RT thread drains.
/// Optionally a LoopWakeup wakes it between deadlines to handle fresh input at once (the
/// event body), on the same thread, without moving the periodic deadlines.
/// A LoopPhase puts the deadlines at a fixed phase on CLOCK_MONOTONIC, so that loops of several
/// processes on one host keep a fixed order (the plant samples, then the controller reads).

#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <thread>

#include "adcs/rt/loop_wakeup.h"
#include "adcs/rt/rt_setup.h"
#include "adcs/rt/spsc_ring.h"
#include "adcs/rt/timing_stats.h"

namespace adcs::rt {

/// Where a loop's deadlines sit on CLOCK_MONOTONIC: the first one at offset_ns + k·grid_ns, the
/// rest one period apart. grid_ns = 0: one period after Start, at no particular phase.
struct LoopPhase {
  std::int64_t grid_ns{0};    ///< > 0 and a multiple of the period, or 0 (unaligned)
  std::int64_t offset_ns{0};  ///< in [0, grid_ns)
};

/// The earliest t ≥ now_ns + period_ns with t ≡ phase.offset_ns (mod phase.grid_ns); with an
/// unaligned phase, now_ns + period_ns. CLOCK_MONOTONIC [ns].
std::int64_t FirstDeadlineNs(std::int64_t now_ns, std::int64_t period_ns, LoopPhase phase);

class CyclicLoop {
 public:
  /// Ring size: 2 s of cycles at 4 kHz; the drain runs several times a second.
  static constexpr std::size_t kRingCapacity = 8192;
  /// The loop thread's name (pthread_setname_np; at most 15 characters).
  static constexpr const char* kThreadName = "adcs_rt_loop";
  using Ring = SpscRing<CycleRecord, kRingCapacity>;

  /// The work of one cycle. Gets the intended wake-up time [ns, CLOCK_MONOTONIC]; returns true
  /// to stop the loop. Must not allocate, lock or block: it runs on the RT thread.
  using Body = std::function<bool(std::int64_t intended_wake_ns)>;
  /// Work done when `wakeup` was notified between deadlines. Gets CLOCK_MONOTONIC now [ns].
  /// Same rules as Body. Not timed as a cycle (the records stay periodic).
  using EventBody = std::function<void(std::int64_t now_ns)>;

  /// @param period_ns  the loop period [ns] > 0.
  /// @param phase      where the deadlines sit (see LoopPhase).
  /// Throws std::invalid_argument for a period ≤ 0 or a phase that breaks LoopPhase's rules.
  CyclicLoop(std::int64_t period_ns, const RtOptions& options, LoopPhase phase = {});
  ~CyclicLoop();
  CyclicLoop(const CyclicLoop&) = delete;
  CyclicLoop& operator=(const CyclicLoop&) = delete;

  /// Starts the loop thread and waits until its RT set-up is done. Rethrows a set-up failure
  /// (require_rt). Returns what the thread obtained.
  RtReport Start(Body body);
  /// As Start(body), and between deadlines calls on_event after each wakeup.Notify().
  /// `wakeup` must outlive the loop.
  RtReport Start(Body body, EventBody on_event, LoopWakeup& wakeup);
  /// Asks the loop to stop after the current cycle (async-signal-safe: an atomic store, and
  /// a futex wake when a LoopWakeup is attached, so the stop does not wait for the deadline).
  void RequestStop() noexcept {
    stop_.store(true, std::memory_order_relaxed);
    if (wakeup_ != nullptr) wakeup_->Notify();
  }
  /// From the body only (the loop thread): moves the next deadline and all later ones by
  /// delta_ns, so that a loop can lock its phase to something outside it (the controller to
  /// its samples' arrivals, across hosts).
  void ShiftDeadlines(std::int64_t delta_ns) noexcept { shift_ns_ += delta_ns; }
  /// Waits for the loop thread to end.
  void Join();
  bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }

  /// The consumer end of the timing ring (one non-RT thread only).
  Ring& records() noexcept { return ring_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }

 private:
  void Loop(const Body& body) noexcept;
  // Sleeps to deadline_ns, calling on_event_ for each notification on the way; false when a
  // stop was requested meanwhile.
  bool SleepHandlingEvents(std::int64_t deadline_ns) noexcept;

  std::int64_t period_ns_;
  RtOptions options_;
  LoopPhase phase_;
  EventBody on_event_;
  LoopWakeup* wakeup_{nullptr};
  std::uint32_t events_seen_{0};  // loop thread only
  std::int64_t shift_ns_{0};      // loop thread only (ShiftDeadlines)
  Ring ring_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace adcs::rt
