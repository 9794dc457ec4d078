#pragma once
/// @file
/// The one poll of the tests: waits until a condition holds, never for a fixed time. On a loaded
/// machine threads and peers come late, never early, so a timeout is a generous upper bound.

#include <chrono>
#include <thread>

namespace adcs::test_support {

/// Polls `done` every `poll` until it holds (true) or `timeout` has passed (false).
template <typename F>
bool Eventually(F done, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll = std::chrono::milliseconds(5)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(poll);
  }
  return true;
}

}  // namespace adcs::test_support
