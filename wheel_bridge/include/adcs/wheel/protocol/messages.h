#pragma once
/// @file
/// Physical values of the wheel protocol's messages (signal_table.h), without wire details.
/// Wheel indices are 0..kWheelCount-1; wheel k spins about body axis k.

#include <cstdint>

namespace adcs::wheel {

/// Bridge state sent in its heartbeat.
enum class BridgeState : std::uint8_t { kStarting = 0, kRunning = 1, kFailsafe = 2 };

/// Bridge heartbeat (id 0x0F0).
struct BridgeHeartbeat {
  BridgeState state{BridgeState::kStarting};
  std::uint8_t watchdog_trips{0};  ///< Saturating count of watchdog trips.
  std::uint32_t uptime_ms{0};      ///< Time since the bridge started [ms].
};

/// Torque command to one wheel (ids 0x100 + k).
struct TorqueCommand {
  std::uint8_t wheel{0};
  double torque_cmd_nm{0.0};  ///< Commanded torque T_w [N m], |T_w| <= 3 on the wire.
  bool failsafe{false};       ///< True when the bridge watchdog sends zero.
};

/// Speed reference to one wheel (ids 0x110 + k), speed-mode profile.
struct SpeedCommand {
  std::uint8_t wheel{0};
  double speed_ref_radps{0.0};  ///< Wheel speed reference relative to the body [rad/s].
  bool failsafe{false};         ///< True when the bridge watchdog holds the speed.
};

/// Fast telemetry of one wheel (ids 0x180 + k).
struct WheelMotion {
  std::uint8_t wheel{0};
  double speed_radps{0.0};  ///< Wheel speed relative to the body [rad/s], 0.25 rad/s LSB.
  double torque_nm{0.0};    ///< Measured wheel torque ḣ_w [N m].
  /// Counter (mod 128) of the command frame the wheel is applying; meaningful when cmd_valid.
  std::uint8_t cmd_counter{0};
  /// True when the wheel applies command frame cmd_counter; false when it holds (no command
  /// yet, or its watchdog tripped).
  bool cmd_valid{false};
};

/// Status bits of a wheel (WheelHealth byte 3).
struct WheelStatusBits {
  bool enabled{false};
  bool torque_limited{false};
  bool watchdog_tripped{false};
  bool stuck{false};
  bool over_temperature{false};
  bool speed_mode{false};
  bool cmd_rejected{false};
  bool fault{false};
  bool operator==(const WheelStatusBits&) const = default;
};

/// Slow telemetry of one wheel (ids 0x190 + k).
struct WheelHealth {
  std::uint8_t wheel{0};
  double current_a{0.0};          ///< Motor current [A].
  double temperature_degc{0.0};   ///< Motor temperature [°C].
  WheelStatusBits status{};
  std::uint8_t last_cmd_counter{0};  ///< Counter of the last command the wheel accepted.
  std::uint8_t rx_error_count{0};    ///< Command frames the wheel rejected, saturating at 255.
};

}  // namespace adcs::wheel
