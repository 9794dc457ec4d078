#pragma once
/// @file
/// A torque command for the three wheels as the bridge receives it (from the WheelTorqueCommand
/// topic, or a test).

#include <array>
#include <cstdint>

#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

/// The stamp a controller command carried (WheelTorqueCommand.stamp), reported back in the
/// telemetry's `answers`. seq 0: no command.
struct CommandStamp {
  std::uint64_t seq{0};      ///< The controller's per-writer seq (>= 1 for a real command).
  std::int64_t mono_ns{0};   ///< CLOCK_MONOTONIC at the controller when it was made [ns].
  std::int64_t real_ns{0};   ///< CLOCK_REALTIME at the controller when it was made [ns].
};

struct TorqueCommandSet {
  /// Commanded torque T_w per wheel [N m], before the wheel limit; wheel k about body axis k.
  std::array<double, kWheelCount> torque_cmd_nm{};
  /// CLOCK_MONOTONIC at the controller [ns], and a strictly increasing sequence (>= 1) the bridge
  /// orders commands by.
  std::int64_t stamp_mono_ns{0};
  std::uint64_t seq{0};
  /// The controller's own seq and CLOCK_REALTIME stamp [ns] (with stamp_mono_ns: the command's
  /// stamp). seq above is the bridge's ordering; these are only reported back.
  std::uint64_t source_seq{0};
  std::int64_t stamp_real_ns{0};
};

/// Why the bridge refused a command (it is counted and does not feed the watchdog).
enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kNotFinite,    ///< A torque is NaN or infinite.
  kNotNewer,     ///< seq is not larger than the last accepted seq (repeated or old sample).
};

}  // namespace adcs::wheel
