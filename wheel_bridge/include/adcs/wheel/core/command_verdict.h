#pragma once
/// @file
/// What the bridge does with a torque command (adcs/common/torque_command.h: from the
/// WheelTorqueCommand topic, or a test).

#include <cstdint>

#include "adcs/common/torque_command.h"

namespace adcs::wheel {

/// Why the bridge refused a command (it is counted and does not feed the watchdog).
enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kNotFinite,    ///< A torque is NaN or infinite.
  kNotNewer,     ///< order is not larger than the last accepted order (repeated or old sample).
};

}  // namespace adcs::wheel
