#pragma once
/// @file
/// Rolling-counter check for one stream (one CAN id). Pure, no allocation.
///
/// With d = (counter − last accepted) mod 256:
///   d == 0          → kRepeatedCounter (a frozen or duplicated sender), rejected;
///   d >= 128        → kStaleCounter (an older frame), rejected;
///   1 <= d < 128    → accepted; d − 1 frames were lost and are added to lost().
/// The first frame, and the first after Reset(), is accepted as is. A sender that restarted
/// (its counter jumped back) is re-synchronised after kResyncAfter consecutive stale frames
/// that are in sequence among themselves; repeated frames never re-synchronise.

#include <cstdint>

#include "adcs/wheel/protocol/frame_status.h"

namespace adcs::wheel {

class CounterTracker {
 public:
  /// In-sequence stale frames after which the stream is re-synchronised on the next one.
  static constexpr int kResyncAfter = 3;

  /// kOk (accepted), kRepeatedCounter or kStaleCounter.
  FrameStatus Check(std::uint8_t counter) noexcept;
  /// Forget the stream (e.g. after a telemetry timeout): the next frame is accepted.
  void Reset() noexcept;
  /// Frames known to be lost (counter gaps) since construction.
  std::uint64_t lost() const noexcept { return lost_; }
  /// Times the stream was re-synchronised after a sender restart.
  std::uint64_t resyncs() const noexcept { return resyncs_; }

 private:
  bool synced_{false};
  std::uint8_t last_{0};
  std::uint8_t last_rejected_{0};
  int stale_streak_{0};
  std::uint64_t lost_{0};
  std::uint64_t resyncs_{0};
};

}  // namespace adcs::wheel
