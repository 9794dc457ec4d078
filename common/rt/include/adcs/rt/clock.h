#pragma once
/// @file
/// The one clock of every periodic loop: CLOCK_MONOTONIC in integer nanoseconds, and the one
/// absolute-time sleep (std::this_thread::sleep_until may sleep relatively).
///
/// Test only: $ADCS_TEST_CLOCK_OFFSET_NS (an integer, read once) shifts both of this
/// process's clocks as seen through NowNs, RealNowNs and every absolute sleep, as if it ran on
/// another host whose clocks differ by that much (tests/netns/clock_test.cpp).

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <ctime>

namespace adcs::rt {

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;
inline constexpr const char* kTestClockOffsetEnvVar = "ADCS_TEST_CLOCK_OFFSET_NS";

/// This process's test clock offset [ns] (0 unless $ADCS_TEST_CLOCK_OFFSET_NS is set).
inline std::int64_t TestClockOffsetNs() noexcept {
  static const std::int64_t offset_ns = [] {
    const char* v = std::getenv(kTestClockOffsetEnvVar);
    return v == nullptr ? std::int64_t{0} : static_cast<std::int64_t>(std::strtoll(v, nullptr, 10));
  }();
  return offset_ns;
}

/// CLOCK_MONOTONIC now [ns].
inline std::int64_t NowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec + TestClockOffsetNs();
}

/// CLOCK_REALTIME now [ns] (for stamps read by people; never for timing).
inline std::int64_t RealNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec + TestClockOffsetNs();
}

/// deadline_ns of NowNs's clock as the kernel's CLOCK_MONOTONIC, for absolute sleeps.
inline timespec KernelMonotonic(std::int64_t deadline_ns) noexcept {
  const std::int64_t kernel_ns = deadline_ns - TestClockOffsetNs();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(kernel_ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(kernel_ns % kNsPerSecond);
  return ts;
}

/// Sleeps until NowNs() reaches deadline_ns (absolute), resuming after signals.
inline void SleepUntil(std::int64_t deadline_ns) noexcept {
  const timespec ts = KernelMonotonic(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace adcs::rt
