#pragma once
/// @file
/// The controller process: reads attitude, body rate and wheel momentum, runs the law of
/// adcs_control, publishes the wheel torque command.
/// - realtime: a SCHED_FIFO periodic loop (adcs/rt/cyclic_loop.h) reads the newest samples
///   without waiting; when any input is missing, late (older than the reader's requested
///   deadline) or followed by a DDS deadline miss, it commands zero torque (safe mode) until
///   fresh valid data returns, then resets the law's memory and resumes.
/// - lockstep: the law runs once for each sensor-set sample (one per plant step), on the DDS
///   listener thread, and answers it; no deadline logic.
/// Bad samples never reach the law (SensorInputs / LockstepInput reject and count them).
/// With --standby, a hot standby of the primary controller (ControllerOptions::standby).

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "adcs/control/attitude_law.h"
#include "adcs/dds/endpoints.h"
#include "adcs/dds/exit_codes.h"
#include "adcs/dds/node_harness.h"
#include "adcs/dds/rig_options.h"
#include "adcs/recorder/recorder.h"
#include "adcs/rt/spsc_ring.h"
#include "lockstep_input.h"
#include "sensor_inputs.h"

namespace adcs::controller {

/// Fills `command` as command `seq`, stamped now, answering the attitude sample `answered` and
/// the rate sample rate_seq: the law's output, or (safe) zero torque and S = 0 in safe mode.
/// Its satellite_id is left as it is.
void FillCommand(adcs::msg::WheelTorqueCommand& command, std::uint64_t seq,
                 const control::ControlOutput& out, const MeasuredAttitude& answered,
                 std::uint64_t rate_seq, bool safe) noexcept;

/// The law's input from the newest attitude, body rate and wheel samples.
control::ControlInput InputOf(const MeasuredAttitude& a, const MeasuredRate& r,
                              const MeasuredWheels& w);

struct ControllerOptions {
  dds::RigOptions rig;
  /// Controller preset YAML (deploy/controllers/*.yaml).
  std::string controller_file{"deploy/controllers/pd_smc.yaml"};
  /// Scenario YAML: only its reference (q_IR, w_IR_B) is read.
  std::string scenario_file{"deploy/scenarios/nominal.yaml"};
  /// Write counters and timing here at exit ("" = none).
  std::string stats_file;
  /// Stop after this long [s]; 0 = run until SIGINT/SIGTERM.
  double duration_s{0.0};
  /// Realtime clock: the loop wakes this long after each sensor instant of a plant on the same
  /// host [µs], less than the control period. 500: past the sample's delivery (the UDPv4
  /// one-way p99 is ~75 µs here) and halfway between the plant's 1 ms steps.
  std::int64_t phase_us{500};
  /// What the realtime phase is measured from. kClock: the plant's sensor instants, on this
  /// host's CLOCK_MONOTONIC (plant on this host). kArrival: the samples' arrival here, tracked
  /// each cycle (the plant on another host, whose clock this one does not share).
  enum class PhaseLock { kClock, kArrival } phase_lock{PhaseLock::kClock};
  /// A hot standby (realtime only): the same law on the same samples, its commands published
  /// with a lower ownership strength (idl::qos::kStandbyOwnershipStrength), so the readers use
  /// them only while the primary's are missing. Participant, loop timing and the default
  /// security role are "controller_standby".
  bool standby{false};
  /// Lockstep: record the loop's own topics into this MCAP file ("" = no). The recorder's
  /// readers go on this process's participant (recorder::RecorderOptions::shared_participant):
  /// the sensor set reaches them in the controller's own datagram and the commands in-process,
  /// so no writer sends anything more. The recorder_* reader profiles must be loaded.
  std::string record_file;
};

class ControllerNode {
 public:
  /// Loads the preset and the scenario's reference, builds the law and the DDS entities.
  /// Throws config::ConfigError / std::runtime_error with a clear message.
  explicit ControllerNode(const ControllerOptions& options);
  ~ControllerNode();

  /// Waits for the plant, runs until stopped, writes the stats file. Returns kDone (a run
  /// until stopped is done when stopped). Throws dds::DiscoveryTimeout.
  dds::Outcome Run();

 private:
  bool Cycle(std::int64_t intended_ns) noexcept;  // one realtime period, on the RT thread
  // PhaseLock::kArrival: moves the loop's deadlines towards phase_us after a's arrival.
  void LockPhaseTo(const MeasuredAttitude& a, std::int64_t intended_ns) noexcept;
  // One lockstep step, on the listener thread.
  void LockstepStep(const MeasuredAttitude& a, const MeasuredRate& r, const MeasuredWheels& w);
  void Publish(const control::ControlOutput& out, const MeasuredAttitude& answered,
               std::uint64_t rate_seq, bool safe) noexcept;
  void WaitForPlant();
  void StartRecorder();  // --record: before the inputs, so the first sensor set is recorded
  nlohmann::json Stats() const;
  std::uint64_t DeadlineMisses() const;  // over the inputs of the clock mode
  std::uint64_t Rejected() const;        // samples rejected, over the inputs of the clock mode
  /// Calls f(inputs) with the inputs of the clock mode: LockstepInput or SensorInputs.
  template <typename F>
  decltype(auto) WithInputs(F&& f) const {
    if (lockstep_input_) return f(*lockstep_input_);
    return f(*inputs_);
  }

  ControllerOptions options_;
  std::unique_ptr<control::AttitudeLaw> law_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>> command_writer_;
  std::unique_ptr<recorder::Recorder> recorder_;  // --record; after participant_: goes first
  std::unique_ptr<SensorInputs> inputs_;             // realtime
  std::unique_ptr<LockstepInput> lockstep_input_;    // lockstep
  std::unique_ptr<dds::NodeHarness> harness_;  // the loop, the supervisor; from Run()
  adcs::msg::WheelTorqueCommand command_;  // preallocated, written by one thread only
  std::mutex lockstep_mutex_;              // listener threads only, never the RT loop
  // RT-loop state.
  bool safe_{true};
  bool controlled_once_{false};
  std::uint64_t misses_seen_{0};
  std::int64_t miss_time_ns_{0};
  // Age of the attitude sample each commanding cycle used (now − its arrival here) [ns].
  std::unique_ptr<rt::SpscRing<std::int64_t, 4096>> age_ring_;
  std::vector<std::int64_t> ages_ns_;  // supervisor thread
  // Counters read by the supervisor.
  std::atomic<std::uint64_t> commands_{0};
  std::atomic<std::uint64_t> safe_commands_{0};
  std::atomic<std::uint64_t> safe_episodes_{0};
  std::atomic<std::uint64_t> safe_exits_{0};
  std::atomic<bool> in_safe_mode_{true};
};

}  // namespace adcs::controller
