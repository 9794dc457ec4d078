#include "adcs/rt/loop_wakeup.h"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <climits>
#include <ctime>

#include "adcs/rt/clock.h"

namespace adcs::rt {
namespace {

// std::atomic<std::uint32_t> is a plain 32-bit word on Linux: the futex operates on it.
std::uint32_t* Word(const std::atomic<std::uint32_t>& a) {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  return const_cast<std::uint32_t*>(reinterpret_cast<const std::uint32_t*>(&a));
}

}  // namespace

void LoopWakeup::Notify() noexcept {
  count_.fetch_add(1, std::memory_order_release);
  syscall(SYS_futex, Word(count_), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

void LoopWakeup::WaitUntil(std::uint32_t seen, std::int64_t deadline_ns) const noexcept {
  const timespec ts = KernelMonotonic(deadline_ns);
  // FUTEX_WAIT_BITSET takes an absolute timeout on CLOCK_MONOTONIC (no FUTEX_CLOCK_REALTIME).
  // It returns at once (EAGAIN) when the word no longer equals `seen`.
  syscall(SYS_futex, Word(count_), FUTEX_WAIT_BITSET_PRIVATE, seen, &ts, nullptr,
          FUTEX_BITSET_MATCH_ANY);
}

}  // namespace adcs::rt
