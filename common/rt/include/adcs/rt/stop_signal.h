#pragma once
/// @file
/// SIGINT/SIGTERM → one process-wide stop flag that loops poll (async-signal-safe).

#include <atomic>
#include <csignal>

namespace adcs::rt {

/// The process-wide stop request. Set by SIGINT/SIGTERM once InstallStopHandlers ran.
inline std::atomic<bool>& StopRequested() noexcept {
  static std::atomic<bool> stop{false};
  return stop;
}

/// Which signal asked to stop (0 = none).
inline std::atomic<int>& StopSignal() noexcept {
  static std::atomic<int> sig{0};
  return sig;
}

/// Installs handlers for SIGINT and SIGTERM that set StopRequested().
inline void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = [](int sig) {
    StopSignal().store(sig, std::memory_order_relaxed);
    StopRequested().store(true, std::memory_order_relaxed);
  };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace adcs::rt
