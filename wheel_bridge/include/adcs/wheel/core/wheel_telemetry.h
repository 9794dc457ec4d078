#pragma once
/// @file
/// What the bridge knows about the three wheels, assembled from their telemetry frames. The
/// DDS process copies it into the WheelTelemetry topic.

#include <array>
#include <cstdint>
#include <limits>

#include "adcs/wheel/protocol/frame_status.h"
#include "adcs/wheel/protocol/messages.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

/// One wheel (wheel k spins about body axis k).
struct WheelReading {
  double speed_radps{0.0};     ///< Relative to the body [rad/s] (WheelMotion).
  double momentum_nms{0.0};    ///< I_w · speed [N m s], I_w from the profile.
  double torque_nm{0.0};       ///< Measured ḣ_w [N m] (WheelMotion).
  double current_a{std::numeric_limits<double>::quiet_NaN()};        ///< [A]; NaN until known.
  double temperature_degc{std::numeric_limits<double>::quiet_NaN()}; ///< [°C]; NaN until known.
  WheelStatusBits status{};                 ///< From the last WheelHealth frame.
  std::uint8_t last_cmd_counter{0};         ///< Wheel's echo of the last command it accepted.
  /// From the last motion frame: the counter (mod 128) of the command frame the wheel applies,
  /// valid when cmd_echo_valid (false: the wheel holds, applying no command).
  std::uint8_t cmd_echo{0};
  bool cmd_echo_valid{false};
  std::uint8_t wheel_rx_errors{0};          ///< Command frames the wheel rejected.
  /// True while WheelMotion frames arrive within the telemetry timeout.
  bool fresh{false};
  std::int64_t motion_kernel_stamp_ns{0};   ///< Kernel rx stamp of the last motion frame.
  std::uint64_t motion_frames{0};           ///< Accepted WheelMotion frames.
  std::uint64_t health_frames{0};           ///< Accepted WheelHealth frames.
  std::uint64_t lost_frames{0};             ///< Counter gaps (motion + health).
  std::uint64_t timeouts{0};                ///< Times the wheel went silent.
};

/// The three wheels and the frames the bridge rejected.
struct WheelTelemetrySet {
  std::array<WheelReading, kWheelCount> wheels{};
  /// Rejected frames by reason, indexed by FrameStatus (index 0, kOk, stays 0).
  std::array<std::uint64_t, kFrameStatusCount> rejected{};
  std::uint64_t rejected_total() const {
    std::uint64_t n = 0;
    for (const auto r : rejected) n += r;
    return n;
  }
  std::uint64_t rejected_count(FrameStatus s) const { return rejected[static_cast<std::size_t>(s)]; }
};

}  // namespace adcs::wheel
