#pragma once
/// @file
/// The wheel_bridge process: torque commands from DDS → CAN frames, wheel telemetry frames →
/// the WheelTelemetry topic, in a periodic RT loop (adcs/rt/cyclic_loop.h) at the rig rate.
/// All CAN logic (watchdog, profiles, bad frames, bus faults) is the BridgeCore; this class
/// only wires it to DDS, to the socket and to the timing/latency statistics.
///
/// A new command wakes the loop thread at once (rt::LoopWakeup): its frames are written
/// between periods when this period's have not gone out yet (BridgeCore::CommandFrames).
///
/// Lockstep (--clock lockstep, with wheel_emulator --clock lockstep): no periodic loop. Each
/// command's frames go out on arrival, the bridge then waits for the wheels' answer (every
/// wheel fresh and echoing that command) and publishes one telemetry sample, which plant_sim
/// waits for before it integrates the period. The wall-clock watchdog and telemetry timeout
/// are stretched to the answer timeout: in lockstep a slow host is not a fault, and the
/// plant's answer timeout is the liveness check.
///
/// Latencies measured in the loop (pushed to a lock-free ring, summarised after the run):
///   command → frame: CLOCK_MONOTONIC after the command's frames were written − the command
///     sample's receive time (listener thread);
///   frame → sample: CLOCK_REALTIME after the telemetry sample was written − the kernel
///     receive timestamp (SO_TIMESTAMPNS) of the newest WheelMotion frame it contains.

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/exit_codes.h"
#include "adcs/dds/node_harness.h"
#include "adcs/dds/rig_options.h"
#include "adcs/dds/received.h"
#include "adcs/rt/loop_wakeup.h"
#include "adcs/rt/spsc_ring.h"
#include "adcs/wheel/can/can_socket.h"
#include "adcs/wheel/core/bridge_core.h"

namespace adcs::wheel {

/// One cycle's latencies (see the file comment) [ns]; -1 when the cycle had none.
struct LatencyRecord {
  std::int64_t command_to_frame_ns{-1};
  std::int64_t frame_to_sample_ns{-1};
};

struct BridgeOptions {
  dds::RigOptions rig;
  std::string interface{"vcan0"};
  std::string profile_file{"deploy/wheels/torque_mode.yaml"};
  double watchdog_ms{50.0};           ///< No valid command for this long → zero torque [ms].
  double telemetry_timeout_ms{50.0};  ///< Wheel silent for this long → TIMEOUT fault [ms].
  std::string telemetry_topic{idl::kWheelTelemetryTopic};
  std::string stats_file;             ///< Counters, timing, latencies (JSON) at exit.
  double duration_s{0.0};             ///< 0 = until SIGINT/SIGTERM.
  double answer_timeout_s{5.0};       ///< Lockstep: longest wait for the wheels' answer [s].
  int can_receive_buffer_bytes{0};    ///< The CAN socket's receive queue; 0: the kernel default.
};

class BridgeNode {
 public:
  /// Loads the profile, opens the CAN socket, creates the DDS entities. Throws with a message
  /// naming what failed (ConfigError, CanError, std::runtime_error).
  explicit BridgeNode(const BridgeOptions& options);
  ~BridgeNode();

  /// Runs the loop until stopped or the duration passed, then writes the stats file. Returns
  /// kDone.
  dds::Outcome Run();

 private:
  bool Cycle(std::int64_t now_ns) noexcept;  // RT thread, once per period
  void LockstepTick();                        // lockstep instead of the loop: one wait and step
  // Lockstep: reads frames until the wheels answer command `seq` or deadline_ns passes.
  bool AwaitAnswer(std::uint64_t seq, std::int64_t deadline_ns) noexcept;
  // Lockstep: handles the frames already received, sending nothing.
  void DrainReceived(std::int64_t now_ns) noexcept;
  // Writes the telemetry sample of the core's state; records frame → sample.
  void PublishTelemetry(LatencyRecord& latency) noexcept;
  void OnCommandEvent(std::int64_t now_ns) noexcept;  // RT thread, woken by a new command
  // Hands a newly stored command (if any) to the core; RT thread.
  void TakeNewCommand(std::int64_t now_ns) noexcept;
  // After a send: records command → frame for the command waiting to be written.
  void RecordCommandWritten(bool wheel_frames_written, LatencyRecord& latency) noexcept;
  void DrainLatencies();                     // non-RT: the latency ring into the vectors
  nlohmann::json Stats() const;

  BridgeOptions options_;
  WheelProfile profile_;
  std::unique_ptr<CanSocket> socket_;
  std::unique_ptr<BridgeCore> core_;
  std::unique_ptr<dds::Participant> participant_;
  rt::LoopWakeup command_wakeup_;
  /// The command reader; each admitted command wakes the loop (its frames go out at once).
  using CommandInput = dds::TorqueCommandInput<dds::WakingSlot<ReceivedTorqueCommand>>;
  std::unique_ptr<CommandInput> commands_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTelemetryPubSubType>> telemetry_writer_;
  std::unique_ptr<dds::NodeHarness> harness_;  // the loop, the supervisor; from Run()
  rt::SpscRing<LatencyRecord, 8192> latency_ring_;
  std::vector<std::int64_t> command_to_frame_ns_;
  std::vector<std::int64_t> frame_to_sample_ns_;
  // RT-loop state.
  adcs::msg::WheelTelemetry sample_;
  std::uint64_t command_stores_seen_{0};
  std::uint64_t accepted_seq_{0};             // controller seq of the last accepted command
  std::uint64_t lockstep_answered_{0};
  std::atomic<std::uint64_t> lockstep_unanswered_{0};  // lockstep: the supervisor's own thread
  std::atomic<std::uint64_t> lockstep_resent_{0};      // lockstep: wheel frames written again
  std::uint32_t lockstep_seen_{0};                      // lockstep: the wakeup count handled
  std::int64_t unwritten_command_rx_ns_{-1};  // receive time of a command not yet on the bus
  std::uint64_t rejected_seen_{0};
  std::uint64_t motion_frames_seen_{0};
  // Published by the loop for the supervisor (relaxed atomics: counters only).
  struct Mirror {
    std::array<std::atomic<std::uint64_t>, kFrameStatusCount> rejected{};
    std::atomic<int> bus_state{0};
    std::atomic<std::uint64_t> error_frames{0};
    std::atomic<std::uint64_t> tx_dropped{0};
    std::atomic<std::uint64_t> wheel_timeouts{0};
  };
  void PublishMirror() noexcept;
  void WatchChanges();  // the mirror's log lines, checked once a second: their rate limit
  Mirror mirror_;
  std::atomic<bool> failsafe_{true};
};

}  // namespace adcs::wheel
