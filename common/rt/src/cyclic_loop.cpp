#include "adcs/rt/cyclic_loop.h"

#include <pthread.h>

#include <stdexcept>

#include "adcs/rt/clock.h"

namespace adcs::rt {

std::int64_t FirstDeadlineNs(std::int64_t now_ns, std::int64_t period_ns, LoopPhase phase) {
  const std::int64_t earliest_ns = now_ns + period_ns;
  if (phase.grid_ns == 0) return earliest_ns;
  const std::int64_t behind_ns = (earliest_ns - phase.offset_ns) % phase.grid_ns;  // ≥ 0 here
  return behind_ns == 0 ? earliest_ns : earliest_ns + phase.grid_ns - behind_ns;
}

CyclicLoop::CyclicLoop(std::int64_t period_ns, const RtOptions& options, LoopPhase phase)
    : period_ns_(period_ns), options_(options), phase_(phase) {
  if (period_ns <= 0) throw std::invalid_argument("CyclicLoop: period must be > 0 ns");
  if (phase.grid_ns < 0 || (phase.grid_ns > 0 && phase.grid_ns % period_ns != 0)) {
    throw std::invalid_argument("CyclicLoop: the phase grid must be 0 or a multiple of the period");
  }
  if (phase.grid_ns > 0 && (phase.offset_ns < 0 || phase.offset_ns >= phase.grid_ns)) {
    throw std::invalid_argument("CyclicLoop: the phase offset must lie in [0, grid)");
  }
}

CyclicLoop::~CyclicLoop() {
  RequestStop();
  Join();
}

RtReport CyclicLoop::Start(Body body) {
  std::promise<RtReport> setup;
  std::future<RtReport> obtained = setup.get_future();
  thread_ = std::thread([this, b = std::move(body), &setup]() mutable {
    pthread_setname_np(pthread_self(), kThreadName);  // visible in top -H, ps -L, tests
    try {
      setup.set_value(ApplyRt(options_));
    } catch (...) {
      setup.set_exception(std::current_exception());
      finished_.store(true, std::memory_order_release);
      return;
    }
    Loop(b);
  });
  try {
    return obtained.get();
  } catch (...) {
    Join();
    throw;
  }
}

RtReport CyclicLoop::Start(Body body, EventBody on_event, LoopWakeup& wakeup) {
  on_event_ = std::move(on_event);
  wakeup_ = &wakeup;
  return Start(std::move(body));
}

void CyclicLoop::Join() {
  if (thread_.joinable()) thread_.join();
}

void CyclicLoop::Loop(const Body& body) noexcept {
  std::int64_t next_ns = FirstDeadlineNs(NowNs(), period_ns_, phase_);
  while (!stop_.load(std::memory_order_relaxed)) {
    if (wakeup_ == nullptr) {
      SleepUntil(next_ns);
    } else if (!SleepHandlingEvents(next_ns)) {
      break;  // stopped while asleep
    }
    const std::int64_t woke_ns = NowNs();
    const bool done = body(next_ns);
    const std::int64_t end_ns = NowNs();
    CycleRecord record{woke_ns - next_ns, end_ns - woke_ns, 0};
    next_ns += period_ns_ + shift_ns_;
    shift_ns_ = 0;
    if (end_ns > next_ns) {  // late: skip the missed periods, never burst
      const std::int64_t missed = (end_ns - next_ns) / period_ns_ + 1;
      next_ns += missed * period_ns_;
      record.overruns = static_cast<std::uint32_t>(missed);
    }
    ring_.TryPush(record);
    if (done) break;
  }
  finished_.store(true, std::memory_order_release);
}

bool CyclicLoop::SleepHandlingEvents(std::int64_t deadline_ns) noexcept {
  for (std::int64_t now_ns = NowNs(); now_ns < deadline_ns; now_ns = NowNs()) {
    if (stop_.load(std::memory_order_relaxed)) return false;
    if (const std::uint32_t count = wakeup_->count(); count != events_seen_) {
      events_seen_ = count;  // notifications during a body are handled here, not lost
      on_event_(now_ns);
      continue;
    }
    wakeup_->WaitUntil(events_seen_, deadline_ns);
  }
  return true;
}

}  // namespace adcs::rt
