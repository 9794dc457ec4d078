#pragma once
/// @file
/// The bridge's input: the wheel torque command reader. Its listener validates each sample
/// (satellite, NaN/Inf, sequence per writer; adcs/dds/sample_check.h), and keeps the newest in
/// a lock-free slot that the bridge loop reads without waiting, then wakes the loop (so the
/// command's frames go out at once, not at the next period).

#include <array>
#include <cstdint>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/latest_slot.h"
#include "adcs/dds/sample_check.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/loop_wakeup.h"

namespace adcs::wheel {

/// One accepted command.
struct ReceivedTorqueCommand {
  std::uint64_t seq{0};
  std::int64_t source_mono_ns{0};
  std::int64_t source_real_ns{0};
  /// CLOCK_MONOTONIC here when it was accepted [ns].
  std::int64_t rx_mono_ns{0};
  std::array<double, 3> wheel_torque_cmd_nm{};
  bool safe_mode{false};
};

class CommandInput {
 public:
  /// @param reader_profile  data_reader profile of the QoS file (rt_command_reader).
  /// @param wakeup          notified after each accepted command; must outlive this reader.
  CommandInput(dds::Participant& participant, const std::string& reader_profile,
               std::uint32_t satellite_id, rt::LoopWakeup& wakeup);

  const dds::LatestSlot<ReceivedTorqueCommand>& latest() const { return slot_; }
  int matched() const { return reader_.matched(); }
  std::uint64_t deadline_misses() const { return reader_.deadline_misses(); }
  dds::FaultCounters& faults() { return faults_; }

 private:
  std::uint32_t satellite_id_;
  rt::LoopWakeup& wakeup_;
  dds::LatestSlot<ReceivedTorqueCommand> slot_;
  dds::FaultCounters faults_{idl::kWheelTorqueCommandTopic};
  dds::SequenceGate gate_;
  dds::Reader<adcs::msg::WheelTorqueCommandPubSubType> reader_;
};

}  // namespace adcs::wheel
