#pragma once
/// @file
/// The IDL samples as the receivers' plain values (adcs/common/torque_command.h), converted at
/// the process boundary, and the input of the command topic.

#include <cstdint>

#include "adcs/common/torque_command.h"
#include "adcs/dds/input.h"
#include "adcs/idl/topics.h"

namespace adcs::dds {

/// The stamp of a sample (SourceStamp).
Stamp StampOf(const adcs::msg::SourceStamp& s) noexcept;

/// An admitted WheelTorqueCommand received at rx_mono_ns; `order` is left 0 for the receiver.
ReceivedTorqueCommand TorqueCommandOf(const adcs::msg::WheelTorqueCommand& s, std::int64_t rx_mono_ns) noexcept;

/// The reader of adcs/wheel_torque_command (plant_sim: HandoverSlot; wheel_bridge: WakingSlot).
template <typename Slot>
using TorqueCommandInput = Input<adcs::msg::WheelTorqueCommandPubSubType, ReceivedTorqueCommand, Slot>;

}  // namespace adcs::dds
