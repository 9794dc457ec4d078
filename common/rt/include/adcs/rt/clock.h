#pragma once
/// @file
/// The one clock of every periodic loop: CLOCK_MONOTONIC in integer nanoseconds, and the one
/// absolute-time sleep (std::this_thread::sleep_until may sleep relatively).

#include <cerrno>
#include <cstdint>
#include <ctime>

namespace adcs::rt {

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;

/// CLOCK_MONOTONIC now [ns].
inline std::int64_t NowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

/// CLOCK_REALTIME now [ns] (for stamps read by people; never for timing).
inline std::int64_t RealNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

/// Sleeps until CLOCK_MONOTONIC reaches deadline_ns (absolute), resuming after signals.
inline void SleepUntil(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerSecond);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace adcs::rt
