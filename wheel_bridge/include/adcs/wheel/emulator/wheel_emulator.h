#pragma once
/// @file
/// Three simulated wheels on one CAN socket, one Cycle() per emulator step: read command
/// frames (decode + per-id counter check; rejects counted and reported in WheelHealth), run
/// each wheel's watchdog and physics, send WheelMotion / WheelHealth at their own periods
/// through the configured fault injection. Each motion frame echoes the counter of the last
/// command frame the wheel accepted (CmdValid 0 while its watchdog holds it: no command yet or
/// none within command_timeout_s). No allocation, logging or throwing in Cycle().
///
/// Lockstep (LockstepCycle, wheel_emulator --clock lockstep): the wheels are paced by the
/// commands, not by a clock. Each accepted command frame for wheel k advances that wheel by one
/// control period (steps_per_command steps of step_s) and then sends its motion frame, which
/// echoes that command: the answer the bridge waits for. With no frame for the idle time every
/// wheel repeats its motion frame unchanged (no physics step), so the bridge sees the wheels
/// present before the first command. Wheel k's time is its own steps × step_s; its watchdog
/// and fault windows use it, so a run depends only on the commands, never on the wall clock.

#include <array>
#include <cstdint>

#include "adcs/wheel/can/can_socket.h"
#include "adcs/wheel/emulator/emulator_config.h"
#include "adcs/wheel/emulator/simulated_wheel.h"
#include "adcs/wheel/protocol/counter_tracker.h"
#include "adcs/wheel/protocol/frame_status.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

struct EmulatorCounters {
  std::uint64_t cycles{0};
  std::uint64_t commands_accepted{0};
  std::uint64_t heartbeats{0};
  std::uint64_t heartbeats_rejected{0};  ///< Bridge heartbeats of a repeated or stale counter.
  std::uint64_t frames_handled{0};       ///< Every frame OnCommandFrame was given.
  std::array<std::uint64_t, kFrameStatusCount> rejected{};  ///< By FrameStatus.
  std::uint64_t wrong_mode{0};       ///< Command of the other profile mode (also rejected).
  std::uint64_t watchdog_trips{0};
  std::uint64_t telemetry_sent{0};
  std::uint64_t telemetry_send_failed{0};
  std::uint64_t lockstep_steps{0};   ///< Lockstep: command frames that advanced a wheel.
  std::uint64_t lockstep_idle{0};    ///< Lockstep: idle repeats of the telemetry.
  std::array<std::uint64_t, kFaultKindCount> faults_injected{};  ///< By FaultKind.
};

class WheelEmulator {
 public:
  /// Frames a delay fault can hold at once; further delayed frames are dropped (and counted
  /// as drops).
  static constexpr std::size_t kMaxDelayed = 32;

  explicit WheelEmulator(const EmulatorConfig& config);

  /// One step. Emulator time is cycles × step_s [s], starting at 0; fault windows use it.
  void Cycle(CanSocket& socket) noexcept;
  /// Emulator time of the next cycle [s].
  double time_s() const noexcept { return static_cast<double>(counters_.cycles) * config_.step_s; }

  /// Lockstep: waits up to idle_ns for command frames and handles them (see the file comment).
  /// steps_per_command >= 1: emulator steps per accepted command frame.
  void LockstepCycle(CanSocket& socket, std::int64_t idle_ns, std::uint64_t steps_per_command) noexcept;

  const SimulatedWheel& wheel(int k) const { return wheels_[static_cast<std::size_t>(k)]; }
  const EmulatorCounters& counters() const noexcept { return counters_; }

 private:
  struct WheelState {
    CounterTracker torque_counter{};
    CounterTracker speed_counter{};
    double last_command_s{-1.0};
    bool watchdog_tripped{true};
    bool cmd_rejected{false};
    std::uint8_t last_cmd_counter{0};
    std::uint8_t rx_errors{0};
    std::uint8_t motion_counter{0};
    std::uint8_t health_counter{0};
    std::uint64_t frame_index{0};  ///< Telemetry frames of this wheel (fault selection).
    std::uint64_t steps{0};        ///< Lockstep: physics steps of this wheel.
  };
  struct Delayed {
    can_frame frame{};
    double send_at_s{0.0};
    bool used{false};
  };

  void ReceiveCommands(CanSocket& socket, double t_s) noexcept;
  // The wheel whose command the frame carried and was accepted, else -1.
  int OnCommandFrame(const can_frame& frame, double t_s) noexcept;
  // Wheel k's motion frame, and its health frame when `health`.
  void SendWheelFrames(CanSocket& socket, int k, bool stuck, bool health, double t_s) noexcept;
  // Lockstep: wheel k advanced by steps_per_command steps, then its telemetry.
  void StepWheel(CanSocket& socket, int k, std::uint64_t steps_per_command) noexcept;
  void RejectCommand(int wheel, FrameStatus status) noexcept;
  void SendTelemetry(CanSocket& socket, int wheel, can_frame frame, double t_s) noexcept;
  void SendDelayed(CanSocket& socket, double t_s) noexcept;
  void Send(CanSocket& socket, const can_frame& frame) noexcept;

  EmulatorConfig config_;
  std::array<SimulatedWheel, kWheelCount> wheels_;
  std::array<WheelState, kWheelCount> state_{};
  std::array<Delayed, kMaxDelayed> delayed_{};
  CounterTracker heartbeat_counter_{};
  std::uint64_t motion_every_{1};  ///< Cycles between WheelMotion frames.
  std::uint64_t health_every_{1};  ///< Cycles between WheelHealth frames.
  EmulatorCounters counters_{};
};

}  // namespace adcs::wheel
