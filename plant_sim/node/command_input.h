#pragma once
/// @file
/// The plant's input: the wheel torque command reader. Its listener validates each sample
/// (satellite, NaN/Inf, sequence per writer), keeps the newest in a lock-free slot for the
/// realtime loop, and wakes a lockstep waiter.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/handover_slot.h"
#include "adcs/dds/sample_check.h"
#include "adcs/idl/topics.h"

namespace adcs::plant_node {

/// One accepted command.
struct ReceivedCommand {
  std::uint64_t seq{0};
  /// Stamp of the Attitude sample it answers.
  std::uint64_t answers_seq{0};
  std::int64_t answers_mono_ns{0};
  /// seq of the rate sample the command was computed with (0: none).
  std::uint64_t rate_seq{0};
  /// CLOCK_MONOTONIC here when it was accepted [ns].
  std::int64_t rx_mono_ns{0};
  std::array<double, 3> wheel_torque_cmd_nm{};
  std::array<double, 3> sliding_variable{};
  bool safe_mode{false};
};

class CommandInput {
 public:
  CommandInput(dds::Participant& participant, const std::string& reader_profile,
               std::uint32_t satellite_id);

  const dds::LatestSlot<ReceivedCommand>& latest() const { return slot_.latest(); }
  /// Lockstep: waits until a command answering `seq` arrived; nothing on timeout or stop.
  std::optional<ReceivedCommand> WaitForAnswer(std::uint64_t seq, std::chrono::milliseconds timeout,
                                               const std::atomic<bool>& stop);

  int matched() const { return reader_.matched(); }
  std::uint64_t deadline_misses() const { return reader_.deadline_misses(); }
  std::int64_t deadline_ns() const { return reader_.deadline_ns(); }
  dds::FaultCounters& faults() { return faults_; }

 private:
  std::uint32_t satellite_id_;
  dds::HandoverSlot<ReceivedCommand> slot_;
  dds::FaultCounters faults_{idl::kWheelTorqueCommandTopic};
  dds::SequenceGate gate_;
  dds::Reader<adcs::msg::WheelTorqueCommandPubSubType> reader_;
};

}  // namespace adcs::plant_node
