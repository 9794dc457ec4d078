#pragma once
/// @file
/// The wheel bridge without DDS: what the wheel_bridge process does each cycle, testable with
/// a real vcan socket. The DDS process hands it torque commands (OnCommand) and publishes
/// telemetry() / status(); RunCycle does the CAN side of one cycle.
///
/// Safety: no valid command within watchdog_deadline_ns → the next cycle's frames are
/// zero-torque frames with the Failsafe bit (so zero torque is on the bus within one deadline
/// plus one period of the last valid command), the heartbeat says kFailsafe, and normal
/// frames resume with the first valid command. Rejected commands and frames are counted.
/// Nothing here allocates, locks, logs or throws after construction.

#include <array>
#include <cstdint>

#include <linux/can.h>

#include "adcs/wheel/can/can_socket.h"
#include "adcs/wheel/core/bus_fault_monitor.h"
#include "adcs/wheel/core/command_encoder.h"
#include "adcs/wheel/core/command_watchdog.h"
#include "adcs/wheel/core/telemetry_receiver.h"
#include "adcs/wheel/core/torque_command_set.h"
#include "adcs/wheel/profile/wheel_profile.h"

namespace adcs::wheel {

struct BridgeCoreConfig {
  std::int64_t command_period_ns{1'000'000};       ///< Cycle period [ns] (1 kHz).
  std::int64_t watchdog_deadline_ns{50'000'000};   ///< Longest gap between valid commands [ns].
  std::int64_t telemetry_timeout_ns{50'000'000};   ///< Wheel silent → not fresh [ns].
  std::int64_t heartbeat_period_ns{100'000'000};   ///< BridgeHeartbeat period [ns].
  int max_rx_frames_per_cycle{64};                 ///< Bound on the receive drain per cycle.
};

/// State and counters of the bridge (published with the telemetry).
struct BridgeStatus {
  bool failsafe{true};                 ///< Watchdog expired: zero torque on the bus.
  std::uint64_t watchdog_trips{0};
  std::uint64_t watchdog_recoveries{0};
  std::uint64_t commands_accepted{0};
  std::uint64_t commands_not_finite{0};
  std::uint64_t commands_not_newer{0};
  std::uint64_t cycles{0};
  std::uint64_t rx_drain_limited{0};   ///< Cycles that left frames queued (drain bound hit).
  BusState bus_state{BusState::kActive};
  BusFaultCounters bus{};
};

/// The frames one cycle sends: one per wheel, plus the heartbeat when due.
struct CycleFrames {
  std::array<can_frame, kWheelCount + 1> frames{};
  int count{0};
};

class BridgeCore {
 public:
  /// @param start_ns  CLOCK_MONOTONIC at start [ns] (uptime and heartbeat phase).
  BridgeCore(const BridgeCoreConfig& config, const WheelProfile& profile, std::int64_t start_ns);

  /// A torque command from the controller at now_ns. Accepted ones feed the watchdog.
  CommandVerdict OnCommand(const TorqueCommandSet& command, std::int64_t now_ns) noexcept;
  /// The frames to send in the cycle at now_ns (watchdog evaluated here).
  CycleFrames Cycle(std::int64_t now_ns) noexcept;
  /// A read result and, for kFrame/kErrorFrame, the frame.
  void OnReceive(ReceiveStatus status, const ReceivedFrame& rx, std::int64_t now_ns) noexcept;
  /// The result of sending one frame.
  void OnSend(SendStatus status) noexcept;

  /// One whole cycle on a socket: drain received frames (bounded), then send this cycle's
  /// frames. A frame the kernel cannot queue is dropped and counted, never retried.
  void RunCycle(CanSocket& socket, std::int64_t now_ns) noexcept;

  const WheelTelemetrySet& telemetry() const noexcept { return receiver_.telemetry(); }
  BridgeStatus status() const noexcept;
  const CommandEncoder& encoder() const noexcept { return encoder_; }
  const WheelProfile& profile() const noexcept { return profile_; }

 private:
  BridgeCoreConfig config_;
  WheelProfile profile_;
  std::int64_t start_ns_;
  std::int64_t next_heartbeat_ns_;
  CommandWatchdog watchdog_;
  CommandEncoder encoder_;
  TelemetryReceiver receiver_;
  BusFaultMonitor bus_;
  TorqueCommandSet last_command_{};
  bool have_command_{false};
  bool failsafe_{true};
  std::uint8_t heartbeat_counter_{0};
  BridgeStatus counters_{};
};

}  // namespace adcs::wheel
