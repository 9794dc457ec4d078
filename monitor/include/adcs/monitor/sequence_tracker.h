#pragma once
/// @file
/// Lost samples from the sequence numbers one writer stamps (1, 2, 3, ...): a jump from n to
/// n + k (k > 1) counts k − 1 lost. A seq not above the last one is counted as a duplicate or
/// reordered sample, except seq 1, which means the writer restarted (counted, and the tracker
/// re-arms). seq 0 is invalid (counted, ignored). The seqs a writer sent before the first one
/// received (1 .. first − 1: a reader that matched late) are counted apart, as before_first.

#include <cstdint>

namespace adcs::monitor {

class SequenceTracker {
 public:
  /// What one sample did to the counts.
  enum class Verdict : std::uint8_t { kFirst, kInOrder, kGap, kDuplicateOrOld, kRestart, kInvalid };

  Verdict Observe(std::uint64_t seq) noexcept;

  std::uint64_t received() const noexcept { return received_; }
  std::uint64_t lost() const noexcept { return lost_; }
  std::uint64_t duplicates_or_old() const noexcept { return old_; }
  std::uint64_t restarts() const noexcept { return restarts_; }
  std::uint64_t invalid() const noexcept { return invalid_; }
  std::uint64_t last() const noexcept { return last_; }
  /// first seq received − 1: what the writer sent before this reader saw anything of it.
  std::uint64_t before_first() const noexcept { return before_first_; }
  /// lost / (received in order + lost); 0 when nothing was expected.
  double loss_fraction() const noexcept;
  /// Adds the counts of another tracker (for totals over several writers); `last` is kept.
  void AddCounts(const SequenceTracker& other) noexcept;

 private:
  std::uint64_t last_{0};
  std::uint64_t received_{0};
  std::uint64_t lost_{0};
  std::uint64_t old_{0};
  std::uint64_t restarts_{0};
  std::uint64_t invalid_{0};
  std::uint64_t before_first_{0};
};

}  // namespace adcs::monitor
