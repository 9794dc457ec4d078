#include "adcs/wheel/protocol/counter_tracker.h"

namespace adcs::wheel {

FrameStatus CounterTracker::Check(std::uint8_t counter) noexcept {
  if (!synced_) {
    synced_ = true;
    last_ = counter;
    stale_streak_ = 0;
    return FrameStatus::kOk;
  }
  const auto delta = static_cast<std::uint8_t>(counter - last_);
  if (delta == 0) {
    stale_streak_ = 0;
    return FrameStatus::kRepeatedCounter;
  }
  if (delta >= 128) {
    // A restarted sender counts on from its own start: consecutive stale frames in sequence.
    const bool in_sequence = stale_streak_ > 0 && counter == static_cast<std::uint8_t>(last_rejected_ + 1);
    stale_streak_ = in_sequence ? stale_streak_ + 1 : 1;
    last_rejected_ = counter;
    if (stale_streak_ > kResyncAfter) {
      ++resyncs_;
      last_ = counter;
      stale_streak_ = 0;
      return FrameStatus::kOk;
    }
    return FrameStatus::kStaleCounter;
  }
  lost_ += static_cast<std::uint64_t>(delta - 1U);
  last_ = counter;
  stale_streak_ = 0;
  return FrameStatus::kOk;
}

void CounterTracker::Reset() noexcept {
  synced_ = false;
  stale_streak_ = 0;
}

}  // namespace adcs::wheel
