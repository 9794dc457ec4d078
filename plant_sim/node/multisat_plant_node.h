#pragma once
/// @file
/// plant_sim --satellites M: the plants of satellites K..K+M-1 (K = --satellite) in one
/// process, one participant (in every one's partition) and one realtime loop at the plant step
/// (deploy/RIG.md, "Two layouts"). Each satellite runs its own scenario (--scenario a list,
/// entry i mod its length) and is one keyed instance on one writer per sensor topic; one
/// reader takes the commands of all M, demultiplexed by satellite_id. As plant_sim per
/// satellite: a command older than the reader's deadline (or than that satellite's last
/// deadline miss) gives zero torque, logged and counted. Satellite K's trajectory.csv,
/// metrics.json and plant_stats.json go into OUT/satellite-K/, the process's plant_stats.json
/// into OUT. In lockstep each control period writes every satellite's sensor set and waits
/// for all M answers before integrating the period (as plant_sim: satellite K's trajectory is
/// adcs_sim's of its scenario, whatever M). Model wheels, no sensor faults (refused otherwise).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "adcs/dds/exit_codes.h"
#include "adcs/dds/node_harness.h"
#include "adcs/dds/received.h"
#include "adcs/dds/satellite_demux.h"
#include "adcs/plant/metrics.h"
#include "adcs/plant/scenario.h"
#include "adcs/plant/scenario_plant.h"
#include "adcs/plant/trajectory_csv.h"
#include "adcs/rt/spsc_ring.h"
#include "plant_node.h"

namespace adcs::plant_node {

class MultisatPlantNode {
 public:
  /// Loads every satellite's scenario (same plant step and duration), opens the outputs, builds
  /// the DDS entities. Throws std::invalid_argument for what this mode does not do.
  MultisatPlantNode(const PlantOptions& options, std::uint32_t satellites);
  ~MultisatPlantNode();

  /// Waits for the controller(s), runs the scenarios, writes the outputs (as PlantNode::Run).
  dds::Outcome Run();

 private:
  struct Satellite {
    std::uint32_t id{0};
    std::string scenario_file;
    std::unique_ptr<plant::ScenarioPlant> plant;
    std::unique_ptr<plant::MetricsAccumulator> metrics;      // the supervisor thread's
    std::unique_ptr<plant::TrajectoryCsvWriter> csv;         // the supervisor thread's
    std::uint64_t recorded{0};                               // the supervisor thread's
    // The loop thread's (read after it was joined).
    Eigen::Vector3d held_cmd_nm{Eigen::Vector3d::Zero()};
    Eigen::Vector3d held_s{Eigen::Vector3d::Zero()};
    std::int64_t last_cmd_rx_ns{-1};
    std::int64_t first_cmd_rx_ns{-1};  // its loop closed [ns, CLOCK_MONOTONIC]
    std::uint64_t misses_seen{0};
    std::int64_t miss_time_ns{0};
    bool had_command{false};
    bool safe{false};
    long safe_run_steps{0};
    long longest_safe_steps{0};
    std::uint64_t commands_used{0};
    std::uint64_t safe_episodes{0};
    std::uint64_t safe_steps{0};
  };
  struct Row {  // one plant step of one satellite, loop → supervisor thread
    std::uint32_t index{0};
    plant::TrajectorySample sample;
  };

  bool Lockstep() const { return options_.rig.clock == dds::ClockMode::kLockstep; }
  bool RunRealtime();
  bool RunLockstep();
  void OnCommand(std::uint32_t index, const ReceivedTorqueCommand& c);  // lockstep, listener
  // One step of satellite `sat` into its metrics and CSV (off the loop thread).
  void Record(Satellite& sat, const plant::TrajectorySample& s);
  bool Cycle(std::int64_t intended_ns) noexcept;
  void Step(Satellite& sat, std::uint32_t index, std::int64_t now_ns) noexcept;
  void Publish(std::uint32_t id, std::uint64_t seq, const plant::ScenarioPlant& p) noexcept;
  void WaitForController();
  void Finish(bool completed, double wall_s);

  PlantOptions options_;
  std::uint32_t count_;
  int steps_per_period_{1};
  long total_steps_{0};
  std::int64_t plant_step_ns_{0};
  plant::Scenario first_scenario_;  // the plant step, rate and duration all share
  std::vector<Satellite> satellites_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::AttitudePubSubType>> attitude_writer_;
  std::unique_ptr<dds::Writer<adcs::msg::BodyRatePubSubType>> rate_writer_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTelemetryPubSubType>> wheel_writer_;
  std::unique_ptr<dds::Writer<adcs::msg::SensorSetPubSubType>> set_writer_;  // lockstep only
  using Commands = dds::SatelliteDemux<adcs::msg::WheelTorqueCommandPubSubType, ReceivedTorqueCommand>;
  std::unique_ptr<Commands> commands_;
  std::unique_ptr<dds::NodeHarness> harness_;
  std::unique_ptr<rt::SpscRing<Row, 65536>> rows_;
  // The loop thread's samples (preallocated; Publish never allocates).
  adcs::msg::Attitude attitude_;
  adcs::msg::BodyRate rate_;
  adcs::msg::WheelTelemetry wheels_;
  adcs::msg::SensorSet set_;
  // Lockstep: the answers to the period under way (seq awaited_seq_), counted by the listener.
  std::mutex answer_mutex_;
  std::condition_variable answer_cv_;
  std::uint64_t awaited_seq_{0};
  std::uint32_t answered_{0};
  std::int64_t first_cycle_ns_{-1};
  long step_{0};
  std::atomic<std::uint64_t> safe_episodes_{0};          // all satellites'
  std::atomic<std::uint32_t> last_safe_satellite_{0};    // the id of the latest episode
  std::atomic<std::uint64_t> caught_up_steps_{0};
  std::atomic<double> sim_time_s_{0.0};
};

}  // namespace adcs::plant_node
