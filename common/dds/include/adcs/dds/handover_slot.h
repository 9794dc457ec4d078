#pragma once
/// @file
/// The newest accepted sample of a reader, for both clocks: a realtime loop reads it lock-free
/// (latest(), a seqlock), and a lockstep step blocks until it holds the sample answering that
/// step (WaitFor). The listener stores under a mutex that only lockstep waiters take.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

#include "adcs/dds/latest_slot.h"

namespace adcs::dds {

template <typename T>
class HandoverSlot {
 public:
  /// Listener thread.
  void Store(const T& value) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      slot_.Store(value);
    }
    arrived_.notify_one();
  }

  const LatestSlot<T>& latest() const { return slot_; }

  /// Waits until the newest sample satisfies `answers`; nothing on timeout or stop.
  template <typename Answers>
  std::optional<T> WaitFor(Answers answers, std::chrono::milliseconds timeout,
                           const std::atomic<bool>& stop) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (const auto v = slot_.Load(); v && answers(*v)) return v;
      if (stop.load() || std::chrono::steady_clock::now() >= end) return std::nullopt;
      arrived_.wait_for(lock, std::chrono::milliseconds(20));  // a stop is seen within 20 ms
    }
  }

 private:
  LatestSlot<T> slot_;
  std::mutex mutex_;
  std::condition_variable arrived_;
};

}  // namespace adcs::dds
