#pragma once
/// @file
/// Command watchdog of the bridge: expired when no valid torque command arrived within the
/// deadline. It starts expired (no command yet: zero torque from the first cycle). Pure; the
/// caller passes CLOCK_MONOTONIC time [ns].

#include <cstdint>

namespace adcs::wheel {

class CommandWatchdog {
 public:
  /// @param deadline_ns  longest allowed gap between valid commands [ns] > 0.
  explicit CommandWatchdog(std::int64_t deadline_ns) noexcept : deadline_ns_(deadline_ns) {}

  /// A valid command arrived at now_ns.
  void Feed(std::int64_t now_ns) noexcept;
  /// True when the last valid command is older than the deadline (or there was none). Counts a
  /// trip on the first expired call after a healthy one, a recovery on the reverse.
  bool Expired(std::int64_t now_ns) noexcept;

  std::uint64_t trips() const noexcept { return trips_; }
  std::uint64_t recoveries() const noexcept { return recoveries_; }
  std::int64_t deadline_ns() const noexcept { return deadline_ns_; }

 private:
  std::int64_t deadline_ns_;
  std::int64_t last_feed_ns_{0};
  bool fed_{false};
  bool expired_{true};
  bool ever_healthy_{false};
  std::uint64_t trips_{0};
  std::uint64_t recoveries_{0};
};

}  // namespace adcs::wheel
