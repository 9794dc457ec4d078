#pragma once
/// @file
/// The wheel bridge without DDS: what the wheel_bridge process does each cycle, testable with
/// a real vcan socket. The DDS process hands it torque commands (OnCommand) and publishes
/// telemetry() / status(); RunCycle does the CAN side of one cycle.
///
/// When frames go out: once per period, per wheel. A new command is sent at once on arrival
/// (CommandFrames / RunCommand, called by the loop's early wake-up) if this period's wheel
/// frames have not gone out yet; otherwise, or with no new command, the periodic Cycle sends
/// them (the held command, or fail safe). So the command → frame latency is the wake-up and
/// encode time, not up to one period of waiting, and the bus load stays one frame per wheel
/// per period. A second command within one period waits for the next period.
///
/// Safety: no valid command within watchdog_deadline_ns → the next cycle's frames are
/// zero-torque frames with the Failsafe bit (so zero torque is on the bus within one deadline
/// plus one period of the last valid command), the heartbeat says kFailsafe, and normal
/// frames resume with the first valid command. Rejected commands and frames are counted.
/// A wheel is fresh (present) only after a run of in-sequence telemetry frames, at first
/// contact and after every telemetry timeout (telemetry_receiver.h); until then its frames are
/// held back, and a speed-mode wheel is held, never seeded from them (command_encoder.h).
/// Nothing here allocates, locks, logs or throws after construction.
///
/// Which command the telemetry answers (exact, from the protocol's command echo, see
/// signal_table.h): every command frame sent is remembered per wheel by its counter mod 128,
/// with the controller command it carried (none for a fail-safe or held frame) and the time the
/// bridge first wrote frames carrying that command. A wheel's motion frame echoes the counter
/// of the command frame it applies; that maps back to the command (applied(k)).

#include <array>
#include <cstdint>

#include <linux/can.h>

#include "adcs/wheel/can/can_socket.h"
#include "adcs/wheel/core/bus_fault_monitor.h"
#include "adcs/wheel/core/command_encoder.h"
#include "adcs/wheel/core/command_watchdog.h"
#include "adcs/wheel/core/telemetry_receiver.h"
#include "adcs/wheel/core/command_verdict.h"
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
  std::uint64_t early_sends{0};        ///< Periods whose wheel frames went out on command arrival.
  // Presence and plausibility (telemetry_receiver.h, command_encoder.h), summed over wheels:
  std::uint64_t wheel_presences{0};       ///< Times a wheel became present (a full run).
  std::uint64_t frames_held{0};           ///< Valid frames of wheels not present: held back.
  std::uint64_t presence_run_restarts{0}; ///< Held motion frames out of sequence.
  std::uint64_t implausible_speeds{0};    ///< Held motion frames with an implausible speed.
  std::uint64_t seeds_rejected{0};        ///< Implausible speed-mode seeds, never used.
  BusState bus_state{BusState::kActive};
  BusFaultCounters bus{};
};

/// What a command frame carried: the controller command and CLOCK_MONOTONIC right after the
/// bridge first wrote frames carrying that command [ns]. first_tx_mono_ns 0 means none: a
/// fail-safe or held frame (no command), or not written yet.
struct FrameOrigin {
  Stamp command{};
  std::int64_t first_tx_mono_ns{0};
};

/// Command frames remembered per wheel: the range of the echo (CmdCounter, 7 bits).
inline constexpr std::size_t kEchoWindow = 128;

/// The frames one cycle sends: one per wheel (first, when due), plus the heartbeat when due.
struct CycleFrames {
  std::array<can_frame, kWheelCount + 1> frames{};
  int count{0};
  int wheel_frames{0};  ///< frames[0 .. wheel_frames) are wheel command frames
};

class BridgeCore {
 public:
  /// @param start_ns  CLOCK_MONOTONIC at start [ns] (uptime and heartbeat phase).
  BridgeCore(const BridgeCoreConfig& config, const WheelProfile& profile, std::int64_t start_ns);

  /// A torque command from the controller at now_ns. Accepted ones feed the watchdog.
  CommandVerdict OnCommand(const ReceivedTorqueCommand& command, std::int64_t now_ns) noexcept;
  /// The frames to send in the periodic cycle at now_ns (watchdog evaluated here): this
  /// period's wheel frames unless CommandFrames sent them already, and the heartbeat when due.
  /// Opens the next period.
  CycleFrames Cycle(std::int64_t now_ns) noexcept;
  /// The wheel frames for the newest command, at now_ns between cycles: empty when this
  /// period's frames went out already or no command was ever accepted.
  CycleFrames CommandFrames(std::int64_t now_ns) noexcept;
  /// A read result and, for kFrame/kErrorFrame, the frame.
  void OnReceive(ReceiveStatus status, const ReceivedFrame& rx, std::int64_t now_ns) noexcept;
  /// The result of sending one frame.
  void OnSend(SendStatus status) noexcept;
  /// This cycle's wheel frames were written (at least one queued) at tx_mono_ns
  /// (CLOCK_MONOTONIC [ns]): the first write of a new command is remembered.
  void OnFramesWritten(std::int64_t tx_mono_ns) noexcept;

  /// One whole cycle on a socket: drain received frames (bounded), then send this cycle's
  /// frames. A frame the kernel cannot queue is dropped and counted, never retried. True when
  /// wheel frames were written.
  bool RunCycle(CanSocket& socket, std::int64_t now_ns) noexcept;
  /// CommandFrames sent on the socket; true when wheel frames were written.
  bool RunCommand(CanSocket& socket, std::int64_t now_ns) noexcept;
  /// Lockstep, for a lost frame: the last wheel frames again, byte for byte, of every wheel
  /// whose last motion frame does not answer command `seq` (applied(k)). A wheel that had the
  /// frame and only its answer was lost rejects the copy (same counter): never stepped twice.
  CycleFrames UnansweredFrames(std::uint64_t seq) const noexcept;
  /// UnansweredFrames written on the socket; returns how many were written.
  int ResendUnanswered(CanSocket& socket, std::uint64_t seq) noexcept;

  const WheelTelemetrySet& telemetry() const noexcept { return receiver_.telemetry(); }
  /// How wheel k (0..2) became present, and the frames held back until it was.
  const PresenceCounters& presence(std::size_t k) const noexcept { return receiver_.presence(k); }
  /// What wheel k (0..2) applied when it sent its last motion frame: the origin of the command
  /// frame it echoed; none (first_tx_mono_ns 0) when it echoed none, or before any motion frame.
  const FrameOrigin& applied(std::size_t k) const noexcept { return applied_[k]; }
  /// The command the wheels are applying: of the fresh wheels' applied commands the oldest
  /// (smallest command mono_ns); none (first_tx_mono_ns 0) when a fresh wheel applies none or
  /// no wheel is fresh.
  FrameOrigin answers() const noexcept;
  BridgeStatus status() const noexcept;
  const CommandEncoder& encoder() const noexcept { return encoder_; }
  const WheelProfile& profile() const noexcept { return profile_; }

 private:
  void AppendWheelFrames(std::int64_t now_ns, CycleFrames& out) noexcept;
  /// Writes the frames; returns the wheel frames written (the first write of a command is
  /// remembered, OnFramesWritten).
  int Send(CanSocket& socket, const CycleFrames& frames) noexcept;

  BridgeCoreConfig config_;
  WheelProfile profile_;
  std::int64_t start_ns_;
  std::int64_t next_heartbeat_ns_;
  CommandWatchdog watchdog_;
  CommandEncoder encoder_;
  TelemetryReceiver receiver_;
  BusFaultMonitor bus_;
  std::array<std::array<FrameOrigin, kEchoWindow>, kWheelCount> sent_{};
  std::array<std::size_t, kWheelCount> cycle_slot_{};  ///< sent_ slot of this cycle's frame.
  std::array<bool, kWheelCount> cycle_carries_{};      ///< This cycle's frame carries a command.
  std::array<can_frame, kWheelCount> cycle_frames_{};  ///< The last wheel frames (for a resend).
  std::array<FrameOrigin, kWheelCount> applied_{};
  std::int64_t command_first_tx_ns_{0};                ///< Of last_command_; 0 = not yet.
  ReceivedTorqueCommand last_command_{};
  bool have_command_{false};
  bool failsafe_{true};
  bool wheel_frames_due_{true};  ///< this period's wheel frames are still to be sent
  std::uint8_t heartbeat_counter_{0};
  BridgeStatus counters_{};
};

}  // namespace adcs::wheel
