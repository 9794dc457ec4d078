#pragma once
/// @file
/// A publisher of the rig's topics with a known pattern, to check the monitor against: every
/// step k publishes attitude, body rate and wheel telemetry with seq = k (and, optionally, a
/// torque command answering that attitude, as a controller would), except that a step whose seq
/// is a multiple of `drop_every` is skipped (its seq is used up, so a reader sees a gap), and
/// the source stamps are back-dated by `stamp_delay_ns` (a reader then sees that much age).
/// It is a test and campaign tool, not part of the rig.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "adcs/dds/endpoints.h"
#include "adcs/idl/topics.h"

namespace adcs::monitor {

struct PatternOptions {
  std::uint32_t satellite_id{1};
  /// Skip every seq that is a multiple of this (0 = drop nothing).
  std::uint64_t drop_every{0};
  /// Stamps are this much older than the time of writing [ns] (>= 0).
  std::int64_t stamp_delay_ns{0};
  /// Also publish a torque command answering each attitude sample; the wheel telemetry then
  /// answers that command (answers, command_frame_tx_mono_ns) with bus state ERROR_ACTIVE.
  /// Without: the telemetry answers nothing, bus state NONE.
  bool with_commands{false};
  /// Writer profile of the sensor topics (and commands).
  std::string sensor_profile{adcs::idl::qos::kRtSensorWriter};
  std::string command_profile{adcs::idl::qos::kRtCommandWriter};
  /// Ownership strength of every writer on the EXCLUSIVE topics (unset: the profiles' own).
  std::optional<std::uint32_t> ownership_strength;
};

class PatternSource {
 public:
  /// Creates the writers on `participant`. Throws std::runtime_error on DDS failure.
  PatternSource(dds::Participant& participant, const PatternOptions& options);
  ~PatternSource();
  PatternSource(const PatternSource&) = delete;
  PatternSource& operator=(const PatternSource&) = delete;

  /// One step: the next seq; writes its samples unless the pattern drops it. Returns true when
  /// samples were written.
  bool Step() noexcept;
  /// Waits until every writer matched at least `readers` readers (setup only).
  bool WaitForReaders(int readers, std::chrono::milliseconds timeout) const;

  std::uint64_t seq() const noexcept { return seq_; }
  std::uint64_t written() const noexcept { return written_; }
  std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  struct Writers;
  PatternOptions options_;
  std::unique_ptr<Writers> writers_;
  std::uint64_t seq_{0};
  std::uint64_t written_{0};
  std::uint64_t dropped_{0};
};

}  // namespace adcs::monitor
