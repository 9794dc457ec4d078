#pragma once
/// @file
/// The latency probe's controller-shaped cycle: read the newest attitude sample (lock-free
/// slot, never waiting), publish a torque command answering it. It runs inside common/rt's
/// CyclicLoop, the loop the controller uses, so its wake-up latency is the controller's up to
/// the law's arithmetic (a few µs). The command is zero torque: the probe does not control.

#include <cstdint>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/latest_slot.h"
#include "adcs/idl/topics.h"

namespace adcs::monitor {

/// What the cycle needs from an attitude sample (trivially copyable, for the LatestSlot).
struct AttitudeStamp {
  std::uint64_t seq{0};
  std::int64_t mono_ns{0};
  std::int64_t real_ns{0};
};

class ProbeCycle {
 public:
  /// Reader of adcs/attitude (rt_sensor_reader) and writer of adcs/wheel_torque_command
  /// (rt_command_writer) on `participant`. Throws std::runtime_error on DDS failure.
  ProbeCycle(dds::Participant& participant, std::uint32_t satellite_id);

  /// One cycle (RT thread): no allocation, no lock, no throw.
  void Run() noexcept;

  std::uint64_t commands() const noexcept { return commands_; }
  std::uint64_t attitude_samples() const noexcept { return latest_.stores(); }
  int matched_readers() const noexcept { return command_.matched(); }
  int matched_writers() const noexcept { return attitude_.matched(); }

 private:
  std::uint32_t satellite_id_;
  dds::LatestSlot<AttitudeStamp> latest_;
  dds::Reader<adcs::msg::AttitudePubSubType> attitude_;
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> command_;
  adcs::msg::WheelTorqueCommand sample_;
  std::uint64_t seq_{0};
  std::uint64_t commands_{0};
};

}  // namespace adcs::monitor
