#pragma once
/// @file
/// The skeleton every rig process (plant_sim, controller, wheel_bridge) runs on, so that a
/// process supplies its cycle, its report and its stats, and nothing else:
/// - the periodic RT loop (rt::CyclicLoop) and its timing (TimingReporter), started with the
///   node's cycle, and the "<process>: loop thread ..." line; optional (lockstep runs have no
///   loop: LockMemory() then does what the loop thread would have done to the memory);
/// - the supervisor loop on the calling thread: a tick (a sleep, or the node's own wait),
///   the timing ring drained, the node's drain hook, the "log when this changes" watches, and
///   once a second the timing report and the node's report hook; it stops on SIGINT/SIGTERM
///   (rt::StopRequested), after the duration, or when the loop finished;
/// - Stop(): the loop stopped and joined, the last records drained;
/// - WriteJsonFile: the stats file, with one error naming it.
/// Nothing here runs on the RT thread: the cycle is the node's callable, called by the loop
/// as it is; transitions the cycle makes are published as relaxed atomics and logged here.

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/timing_reporter.h"
#include "adcs/rt/cyclic_loop.h"
#include "adcs/rt/loop_wakeup.h"
#include "adcs/rt/rt_setup.h"

namespace adcs::dds {

/// "Log when this changes": watches of values another thread (usually the RT loop) updates,
/// polled by the supervisor; each change since the last poll calls its log function once, with
/// the new and the previous value, so one episode gives one line however long it lasts.
class ChangeLog {
 public:
  /// Watches `value` (which must outlive this), starting from `initial`. `on_change` is
  /// called as on_change(now, before) or on_change(now).
  template <typename T, typename F>
  void Watch(const std::atomic<T>& value, F on_change, T initial = T{}) {
    watches_.push_back([&value, f = std::move(on_change), last = initial]() mutable {
      const T now = value.load(std::memory_order_relaxed);
      if (now == last) return;
      if constexpr (std::is_invocable_v<F&, T, T>) {
        f(now, last);
      } else {
        f(now);
      }
      last = now;
    });
  }
  /// Checks every watch once, in the order they were added.
  void Poll() {
    for (auto& w : watches_) w();
  }

 private:
  std::vector<std::function<void()>> watches_;
};

/// Writes `j` (2-space indented, newline-terminated) to `path`; throws std::runtime_error
/// "cannot write '<path>'" when the file cannot be written.
void WriteJsonFile(const std::string& path, const nlohmann::json& j);

/// This process's CPU time, user + system (`cpu_s` [s]), and peak resident memory
/// (`max_rss_kib` [KiB]), from getrusage(RUSAGE_SELF).
nlohmann::json ProcessUsageJson();

class NodeHarness {
 public:
  /// The periodic part.
  struct Loop {
    std::int64_t period_ns{0};
    rt::LoopPhase phase{};
    /// Cycles the timing statistics reserve room for (they grow past it, off the RT thread).
    std::size_t expected_cycles{std::size_t{1} << 20};
    rt::CyclicLoop::Body cycle;
    /// Optional: called on the loop thread after each `wakeup->Notify()` between deadlines.
    rt::CyclicLoop::EventBody on_event{};
    rt::LoopWakeup* wakeup{nullptr};
  };

  /// What the supervisor does besides the timing; every hook is optional.
  struct Supervision {
    /// Stop after this long [s]; 0 = no limit.
    double duration_s{0.0};
    /// The tick: sleep this long, unless `wait` is given.
    std::chrono::milliseconds tick{50};
    /// Instead of the sleep: the node's own wait (and work) of one tick; it must return
    /// within about a tick, and soon after a stop was requested.
    std::function<void()> wait;
    /// Every tick, after the timing ring was drained: the node's own rings; once more in Stop().
    std::function<void()> drain;
    /// Once a second, after the timing report: fault counters, the node's own lines.
    std::function<void()> report;
    /// The running total of input deadline misses, for the timing report.
    std::function<std::uint64_t()> deadline_misses;
  };

  /// `process` names the loop in logs and on adcs/loop_timing, as `satellite_id`.
  NodeHarness(Participant& participant, std::string process, std::uint32_t satellite_id,
              const rt::RtOptions& rt);
  /// Stops and joins the loop if it still runs.
  ~NodeHarness();
  NodeHarness(const NodeHarness&) = delete;
  NodeHarness& operator=(const NodeHarness&) = delete;

  /// Starts the loop thread and logs "<process>: loop thread <sched> (pinned|not pinned),
  /// memory locked|not locked". Rethrows the loop's set-up failure (require_rt).
  const rt::RtReport& StartLoop(Loop loop);
  /// Without a loop (lockstep): locks the memory as the loop thread would (unless the options
  /// say not to) and records it in rt_report().
  const rt::RtReport& LockMemory();

  /// Log when `value` changes, checked every tick (episodes: one line each).
  template <typename T, typename F>
  void OnChange(const std::atomic<T>& value, F on_change, T initial = T{}) {
    every_tick_.Watch(value, std::move(on_change), initial);
  }
  /// As OnChange, checked once a second (counters whose lines are rate-limited).
  template <typename T, typename F>
  void OnChangeEverySecond(const std::atomic<T>& value, F on_change, T initial = T{}) {
    every_second_.Watch(value, std::move(on_change), initial);
  }

  /// The supervisor loop, on the calling thread, until rt::StopRequested(), the duration, or
  /// the loop finished (its cycle returned true).
  void Supervise(const Supervision& supervision);
  /// Stops and joins the loop, then drains the timing ring and the node's drain hook once more.
  /// Also polls the watches once more, so a change in the last tick is not left unlogged.
  void Stop();

  bool has_loop() const noexcept { return loop_ != nullptr; }
  /// From the loop's cycle only: rt::CyclicLoop::ShiftDeadlines.
  void ShiftLoopDeadlines(std::int64_t delta_ns) noexcept { loop_->ShiftDeadlines(delta_ns); }
  /// What the loop thread (or LockMemory) obtained.
  const rt::RtReport& rt_report() const noexcept { return rt_report_; }
  /// The loop's timing over the run (TimingReporter::RunJson); null without a loop.
  nlohmann::json TimingJson() const;

 private:
  void DrainAll();

  Participant& participant_;
  std::string process_;
  std::uint32_t satellite_id_;
  rt::RtOptions rt_options_;
  std::unique_ptr<TimingReporter> timing_;
  std::unique_ptr<rt::CyclicLoop> loop_;
  rt::RtReport rt_report_;
  ChangeLog every_tick_;
  ChangeLog every_second_;
  std::function<void()> drain_;  // the running Supervision's, kept for Stop()
};

}  // namespace adcs::dds
