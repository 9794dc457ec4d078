#pragma once
/// @file
/// A single-slot, lock-free "latest value" buffer (a seqlock): one writer (the DDS listener
/// thread) overwrites, any number of readers (the RT loop) copy the newest complete value
/// without locks and without ever waiting for the writer. The payload is stored in atomic
/// words, so concurrent access is race-free by the C++ memory model. The ordering is carried
/// by the atomics themselves (release stores, acquire loads of the words), not by standalone
/// fences, which ThreadSanitizer does not model (GCC: -Wtsan): the tsan build checks exactly
/// this code. On x86-64 both forms compile to plain moves, no fence instruction.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>

namespace adcs::dds {

template <typename T>
class LatestSlot {
  static_assert(std::is_trivially_copyable_v<T>, "LatestSlot holds trivially copyable values");
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  /// Writer side (one thread only). Wait-free.
  void Store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t v = version_.load(std::memory_order_relaxed);
    version_.store(v + 1, std::memory_order_relaxed);  // odd: write in progress
    // Release: a reader that loads (acquire) any of these words also sees the odd version.
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_release);
    version_.store(v + 2, std::memory_order_release);  // even: complete
  }

  /// Reader side: the newest complete value, or nothing before the first Store. Retries only
  /// while a Store is in progress (a few hundred ns at most).
  std::optional<T> Load() const noexcept {
    std::array<std::uint64_t, kWords> words{};
    for (;;) {
      const std::uint64_t before = version_.load(std::memory_order_acquire);
      if (before == 0) return std::nullopt;
      if ((before & 1U) != 0) continue;
      // Acquire: a word of a newer Store makes its odd version visible to the check below,
      // which cannot move above these loads.
      for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_acquire);
      if (version_.load(std::memory_order_relaxed) == before) break;
    }
    T value{};
    std::memcpy(static_cast<void*>(&value), words.data(), sizeof(T));
    return value;
  }

  /// Number of completed stores (0 = empty). Changes whenever a new value was stored.
  std::uint64_t stores() const noexcept { return version_.load(std::memory_order_acquire) / 2; }

 private:
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace adcs::dds
