#pragma once
/// @file
/// One direction of an emulated link, without sockets: frames in with their arrival time, out
/// at their release time, netem's way (deploy/rigs/README.md, "Network faults"):
///   - each frame is duplicated with probability dup (the copy is a frame of its own);
///   - each frame (copy included) is sent at once with probability reorder, ahead of the
///     delayed ones; every other one is delayed by delay ± jitter, uniform, so jitter alone
///     reorders too.
/// The frames live in a pool allocated once; a frame that finds the pool full is dropped and
/// counted. The decisions come from one seeded generator, so the same frames in the same
/// order get the same fates.

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace adcs::linkemu {

/// What the link does to each frame. Valid when 0 <= jitter_ns <= delay_ns, the probabilities
/// lie in [0, 1], and reorder > 0 only with a delay (DelayLine's constructor checks).
struct Impairment {
  std::int64_t delay_ns{0};   ///< fixed delay [ns]
  std::int64_t jitter_ns{0};  ///< the delay varies uniformly in delay ± jitter [ns]
  double dup{0.0};            ///< probability a frame is sent twice [0..1]
  double reorder{0.0};        ///< probability a frame is sent at once, undelayed [0..1]
};

/// One direction's counts. received + duplicated = forwarded + dropped_queue_full +
/// dropped_oversize + send_failed + queued_at_exit.
struct DirectionCounters {
  std::uint64_t received{0};            ///< frames read from the input interface
  std::uint64_t forwarded{0};           ///< frames (copies included) sent on the output one
  std::uint64_t delayed{0};             ///< frames given a delay > 0
  std::uint64_t duplicated{0};          ///< extra copies made by dup
  std::uint64_t reordered{0};           ///< frames sent at once by reorder
  std::uint64_t out_of_order{0};        ///< frames sent after one that arrived later
  std::uint64_t checksums_filled{0};    ///< UDP/TCP checksums the sender's offload left undone
  std::uint64_t dropped_queue_full{0};  ///< frames (or copies) that found the pool full
  std::uint64_t dropped_oversize{0};    ///< frames longer than a pool slot
  std::uint64_t send_failed{0};         ///< sends the output interface refused (e.g. down)
  std::uint64_t queued_at_exit{0};      ///< frames still held when the emulator stopped
  std::uint64_t max_queued{0};          ///< the most frames held at once
};

class DelayLine {
 public:
  /// Bytes of one pool slot: an Ethernet frame of MTU 1500 with a VLAN tag fits.
  static constexpr std::size_t kSlotBytes = 2048;

  /// Throws std::invalid_argument when `impairment` is not valid or capacity_frames is 0.
  DelayLine(const Impairment& impairment, std::size_t capacity_frames, std::uint64_t seed);

  /// Takes a copy of `frame`, which arrived at arrival_ns (CLOCK_MONOTONIC), and of its
  /// duplicate if it gets one; counts what happened. Allocates nothing.
  void Admit(std::span<const std::uint8_t> frame, std::int64_t arrival_ns) noexcept;

  /// The release time of the frame due first [ns], or -1 when none is held.
  std::int64_t next_release_ns() const noexcept;

  /// The frame due first, if its release time is <= now_ns; empty otherwise. Valid until Pop.
  std::span<const std::uint8_t> Due(std::int64_t now_ns) const noexcept;

  /// Releases the frame Due returned; `sent` says whether the output took it.
  void Pop(bool sent) noexcept;

  /// Counts the frames still held as queued_at_exit (at the end of a run).
  void CountHeldAtExit() noexcept;

  std::size_t held() const noexcept { return heap_.size(); }
  const DirectionCounters& counters() const noexcept { return counters_; }
  DirectionCounters& mutable_counters() noexcept { return counters_; }

 private:
  struct Entry {
    std::int64_t release_ns;
    std::uint64_t arrival;  // arrival order; equal release times keep it
    std::uint32_t slot;
  };
  static bool Later(const Entry& a, const Entry& b) noexcept;
  double Uniform01() noexcept;  // [0, 1), from 53 bits of the generator
  void Hold(std::span<const std::uint8_t> frame, std::int64_t arrival_ns, std::uint64_t arrival) noexcept;

  Impairment impairment_;
  std::mt19937_64 rng_;
  std::vector<std::uint8_t> pool_;         // capacity × kSlotBytes
  std::vector<std::uint16_t> length_;      // bytes held in each slot
  std::vector<std::uint32_t> free_slots_;  // a stack
  std::vector<Entry> heap_;                // min-heap on (release_ns, arrival)
  std::uint64_t arrivals_{0};
  std::uint64_t newest_sent_{0};  // arrival number + 1 of the newest frame sent; 0 = none
  DirectionCounters counters_;
};

}  // namespace adcs::linkemu
