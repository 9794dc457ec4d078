#pragma once
/// @file
/// The plant_sim process: the scenario's plant (adcs_plant's ScenarioPlant) advanced at the
/// plant step, publishing attitude, body rate and wheel telemetry at the sensor rate and
/// applying the newest torque command with a zero-order hold.
/// - realtime: an RT loop at the plant step, paced by CLOCK_MONOTONIC. A command older than
///   the reader's requested deadline (or followed by a DDS deadline miss), or none at all, is
///   replaced by zero torque (fail safe), logged once per episode and counted.
/// - lockstep: one control period is integrated only when the command answering that period's
///   measurement has arrived, which reproduces the offline simulator exactly. A controller
///   that does not answer within the timeout ends the run with an error.
/// - wheel source: the plant's own wheel model (eqs. 5-8), or (bus) the wheels measured on the
///   CAN bus: wheel_bridge's telemetry (applied torque, momentum) drives the body instead. In
///   realtime, telemetry missing, older than the reader's deadline, or reporting a wheel
///   timeout gives zero body torque (fail safe), logged once per episode and counted. In
///   lockstep each period waits for the telemetry that answers its command (the bridge and the
///   emulator in lockstep too), so the chain's result does not depend on the host's speed.
/// The truth trajectory (CSV) and metrics (JSON) are those of the offline tool.

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adcs/dds/exit_codes.h"
#include "adcs/dds/node_harness.h"
#include "adcs/dds/rig_options.h"
#include "adcs/plant/metrics.h"
#include "adcs/plant/scenario.h"
#include "adcs/plant/scenario_plant.h"
#include "adcs/plant/trajectory_csv.h"
#include "adcs/dds/received.h"
#include "sensor_output.h"
#include "measured_wheels.h"

namespace adcs::plant_node {

/// Where the wheel torque on the body comes from.
enum class WheelSource { kModel, kBus };

struct PlantOptions {
  dds::RigOptions rig;
  std::string scenario_file{"deploy/scenarios/nominal.yaml"};
  /// Folder for trajectory.csv, metrics.json, plant_stats.json (created if missing).
  std::string out_dir{"."};
  /// CSV row spacing [s]; 0 = every plant step.
  double csv_every_s{0.1};
  /// Override the scenario's duration [s]; 0 = keep it.
  double duration_s{0.0};
  /// Lockstep: how long to wait for the answer to one step before giving up [s].
  double answer_timeout_s{5.0};
  /// Lockstep: readers (observers such as the monitor) to wait for on each sensor topic
  /// before the first step, within the discovery timeout; 0 = none.
  int wait_for_observers{0};
  /// Lockstep: readers of the sensor set that write no command (the recorder) to wait for as
  /// well: the sensor set's readers must outnumber the command writers by this; 0 = none.
  int wait_for_set_observers{0};
  /// The plant's own wheel model, or the wheels measured on the bus.
  WheelSource wheel_source{WheelSource::kModel};
  /// Bus mode: the topic of wheel_bridge's measured telemetry.
  std::string measured_wheel_topic{idl::kMeasuredWheelTelemetryTopic};
};

class PlantNode {
 public:
  /// Loads the scenario (the control period becomes 1 / rate_hz; it must be a whole number of
  /// plant steps), opens the outputs, builds the DDS entities. Throws with a clear message.
  explicit PlantNode(const PlantOptions& options);
  ~PlantNode();

  /// Waits for the controller, runs the scenario, writes the outputs. Returns kDone when the
  /// scenario ran to its end, kStopped when a signal stopped it first. Throws
  /// dds::DiscoveryTimeout (the peer never appeared), dds::PeerLost (it stopped answering).
  dds::Outcome Run();

 private:
  struct StepRecord {  // one plant step, RT loop → writer thread
    plant::TrajectorySample sample;
  };

  bool RunRealtime();
  bool RunLockstep();
  // One loop cycle on the RT thread: the plant steps due by intended_ns, usually one.
  bool Cycle(std::int64_t intended_ns) noexcept;
  bool Step(std::int64_t now_ns) noexcept;  // one plant step on the RT thread
  void AdvanceWithBusWheels(std::int64_t now_ns) noexcept;  // bus mode, on the RT thread
  void Record(const plant::TrajectorySample& s);
  void WaitForController();
  void Finish(bool completed, double wall_s);

  PlantOptions options_;
  plant::Scenario scenario_;
  int steps_per_period_{1};
  long total_steps_{0};
  std::unique_ptr<plant::ScenarioPlant> plant_;
  std::unique_ptr<plant::MetricsAccumulator> metrics_;
  std::unique_ptr<plant::TrajectoryCsvWriter> csv_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<SensorOutput> sensors_;
  using CommandInput = dds::TorqueCommandInput<dds::HandoverSlot<ReceivedTorqueCommand>>;
  std::unique_ptr<CommandInput> commands_;
  std::unique_ptr<WheelInput> wheels_;  // bus mode only
  std::unique_ptr<dds::NodeHarness> harness_;  // the loop, the supervisor; from Run()
  std::unique_ptr<rt::SpscRing<plant::TrajectorySample, 16384>> trajectory_ring_;
  std::unique_ptr<rt::SpscRing<std::int64_t, 4096>> round_trip_ring_;
  std::vector<std::int64_t> round_trips_ns_;
  // RT-loop state.
  Eigen::Vector3d held_cmd_nm_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d held_s_{Eigen::Vector3d::Zero()};
  std::int64_t last_cmd_rx_ns_{-1};  // the receive time of the last command counted
  long safe_run_steps_{0};      // plant steps of the zero-torque episode under way
  long longest_safe_steps_{0};  // the longest episode [plant steps]
  bool had_command_{false};
  bool safe_{false};
  std::uint64_t misses_seen_{0};
  std::int64_t miss_time_ns_{0};
  WheelFlags flags_;
  std::atomic<std::uint64_t> safe_episodes_{0};
  std::atomic<std::uint64_t> safe_steps_{0};
  std::atomic<std::uint64_t> commands_used_{0};
  bool wheels_stale_{false};
  std::atomic<std::uint64_t> wheel_stale_episodes_{0};
  std::atomic<std::uint64_t> wheel_stale_steps_{0};
  std::atomic<std::uint64_t> wheel_samples_used_{0};
  std::int64_t last_wheel_rx_ns_{0};
  std::uint64_t recorded_{0};
  std::int64_t plant_step_ns_{0};
  std::int64_t first_cycle_ns_{-1};  // intended time of step 0 [ns, CLOCK_MONOTONIC]
  std::atomic<std::uint64_t> caught_up_steps_{0};
  std::atomic<std::uint64_t> torque_from_bad_data_{0};  // see Step()
  std::atomic<double> sim_time_s_{0.0};  // the plant's time after the last cycle [s], for logs
};

}  // namespace adcs::plant_node
