#include "adcs/monitor/sequence_tracker.h"

namespace adcs::monitor {

SequenceTracker::Verdict SequenceTracker::Observe(std::uint64_t seq) noexcept {
  if (seq == 0) {
    ++invalid_;
    return Verdict::kInvalid;
  }
  if (last_ == 0) {
    before_first_ = seq - 1;
    last_ = seq;
    ++received_;
    return Verdict::kFirst;
  }
  if (seq > last_) {
    const std::uint64_t gap = seq - last_ - 1;
    lost_ += gap;
    last_ = seq;
    ++received_;
    return gap == 0 ? Verdict::kInOrder : Verdict::kGap;
  }
  if (seq == 1) {
    ++restarts_;
    last_ = seq;
    ++received_;
    return Verdict::kRestart;
  }
  ++old_;
  return Verdict::kDuplicateOrOld;
}

void SequenceTracker::AddCounts(const SequenceTracker& other) noexcept {
  received_ += other.received_;
  lost_ += other.lost_;
  old_ += other.old_;
  restarts_ += other.restarts_;
  invalid_ += other.invalid_;
  before_first_ += other.before_first_;
}

double SequenceTracker::loss_fraction() const noexcept {
  const std::uint64_t expected = received_ + lost_;
  return expected == 0 ? 0.0 : static_cast<double>(lost_) / static_cast<double>(expected);
}

}  // namespace adcs::monitor
