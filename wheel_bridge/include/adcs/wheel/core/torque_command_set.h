#pragma once
/// @file
/// A torque command for the three wheels as the bridge receives it (from the WheelTorqueCommand
/// topic, or a test).

#include <array>
#include <cstdint>

#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

struct TorqueCommandSet {
  /// Commanded torque T_w per wheel [N m], before the wheel limit; wheel k about body axis k.
  std::array<double, kWheelCount> torque_cmd_nm{};
  /// Source stamp: CLOCK_MONOTONIC at the controller [ns] and its per-writer sequence (>= 1).
  std::int64_t stamp_mono_ns{0};
  std::uint64_t seq{0};
};

/// Why the bridge refused a command (it is counted and does not feed the watchdog).
enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kNotFinite,    ///< A torque is NaN or infinite.
  kNotNewer,     ///< seq is not larger than the last accepted seq (repeated or old sample).
};

}  // namespace adcs::wheel
