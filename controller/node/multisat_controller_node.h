#pragma once
/// @file
/// controller --satellites M: the laws of satellites K..K+M-1 (K = --satellite) in one
/// process, one participant (in every one's partition) and one realtime loop at the control
/// period (deploy/RIG.md, "Two layouts"). One reader per sensor topic, demultiplexed by
/// satellite_id into each satellite's latest-value slots, and one writer of the M keyed command
/// instances. Per satellite as the controller: inputs missing, older than the readers' deadline
/// or than that satellite's last deadline miss give a safe-mode command (zero torque), and its
/// law is reset when fresh data returns. Each satellite's law has its own scenario's reference
/// (--scenario a list, entry i mod its length). --stats FILE: the process's counters there and
/// satellite K's in DIR(FILE)/satellite-K/controller_stats.json. In lockstep one reader of the
/// sensor sets of all M answers each set with its satellite's law on the listener thread. With
/// --phase-lock clock, no --standby, no --record (refused otherwise).

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "adcs/control/attitude_law.h"
#include "adcs/dds/exit_codes.h"
#include "adcs/dds/node_harness.h"
#include "adcs/dds/satellite_demux.h"
#include "controller_node.h"
#include "lockstep_input.h"
#include "sensor_inputs.h"

namespace adcs::controller {

class MultisatControllerNode {
 public:
  /// Loads the preset and every satellite's reference, builds the DDS entities. Throws
  /// std::invalid_argument for what this mode does not do.
  MultisatControllerNode(const ControllerOptions& options, std::uint32_t satellites);
  ~MultisatControllerNode();

  /// Waits for the plant, runs until --duration, a stop or the plant's leaving; writes the stats.
  dds::Outcome Run();

 private:
  struct Satellite {
    std::uint32_t id{0};
    std::unique_ptr<control::AttitudeLaw> law;
    // The loop thread's (read after it was joined).
    bool safe{true};
    bool controlled_once{false};
    std::uint64_t misses_seen{0};
    std::int64_t miss_time_ns{0};
    std::uint64_t seq{0};
    std::uint64_t sent{0};
    std::uint64_t safe_commands{0};
    std::uint64_t safe_episodes{0};  // entries into safe mode after control began
  };

  bool PlantMatched() const;
  std::uint64_t MatchedDeadlineMisses() const;
  std::uint64_t DeadlineMisses(std::uint32_t index) const;
  bool Cycle(std::int64_t intended_ns) noexcept;
  void ControlOne(Satellite& sat, std::uint32_t index, std::int64_t now_ns) noexcept;
  void LockstepStep(std::uint32_t index, const MeasuredSet& m);  // the listener thread's
  void WriteStats() const;

  ControllerOptions options_;
  std::uint32_t count_;
  std::int64_t period_ns_;
  std::vector<Satellite> satellites_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>> command_writer_;
  template <typename PubSubT, typename Value>
  using Demux = dds::SatelliteDemux<PubSubT, Value>;
  std::unique_ptr<Demux<adcs::msg::AttitudePubSubType, MeasuredAttitude>> attitude_;
  std::unique_ptr<Demux<adcs::msg::BodyRatePubSubType, MeasuredRate>> rate_;
  std::unique_ptr<Demux<adcs::msg::WheelTelemetryPubSubType, MeasuredWheels>> wheels_;
  std::unique_ptr<Demux<adcs::msg::SensorSetPubSubType, MeasuredSet>> sets_;  // lockstep
  std::unique_ptr<dds::NodeHarness> harness_;
  std::int64_t max_age_ns_{0};  // the readers' smallest deadline: older data is stale
  std::atomic<std::uint64_t> safe_episodes_{0};        // all satellites'
  std::atomic<std::uint32_t> last_safe_satellite_{0};  // the id of the latest episode
  adcs::msg::WheelTorqueCommand command_;  // the loop's (lockstep: the listener's)
  std::mutex lockstep_mutex_;              // lockstep: the listener's answer against the stop
  bool lockstep_stopped_{false};
};

}  // namespace adcs::controller
