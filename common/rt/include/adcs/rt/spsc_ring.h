#pragma once
/// @file
/// A bounded single-producer single-consumer ring: the RT loop pushes, one non-RT thread pops.
/// Lock-free and wait-free; never allocates after construction. A full ring drops the new item
/// and counts it (the loop never waits for the logger).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>

namespace adcs::rt {

/// Capacity must be a power of two. T must be copy-assignable without allocating (fixed-size values).
template <typename T, std::size_t Capacity>
class SpscRing {
  static_assert((Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two");
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>);

 public:
  /// Producer side. False (and one more drop counted) when the ring is full.
  bool TryPush(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == Capacity) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    items_[head & (Capacity - 1)] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer side. Empty optional when there is nothing to read.
  std::optional<T> TryPop() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return std::nullopt;
    const T item = items_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return item;
  }

  /// Items the producer had to drop because the consumer was behind.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::array<T, Capacity> items_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace adcs::rt
