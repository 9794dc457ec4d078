#pragma once
/// @file
/// What adcs_multisat_plant and adcs_multisat_controller share (issue #15's alternative
/// layout, deploy/RIG.md "Two layouts"): the command line, the participant in the partitions
/// of all its satellites, one reader demultiplexed by satellite_id into a latest-value slot per
/// satellite, and the process's CPU time and peak memory. Benchmark code, not the product.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/exit_codes.h"
#include "adcs/dds/latest_slot.h"
#include "adcs/dds/rig_options.h"
#include "adcs/dds/sample_check.h"
#include "adcs/rt/stop_signal.h"

namespace adcs::multisat {

/// The command line of both programs: the rig's options (AddRigOptions) without --satellite,
/// and the satellites first_id..first_id + satellites - 1.
struct MultisatOptions {
  dds::RigOptions rig;
  std::uint32_t satellites{1};
  std::uint32_t first_id{1};
  /// How long the loop runs [s].
  double seconds{10.0};
  std::string scenario_file{"deploy/scenarios/nominal.yaml"};
};

/// Adds the rig's options, --satellites, --first-id, --seconds, --scenario to app.
inline void AddMultisatOptions(CLI::App& app, MultisatOptions& o) {
  dds::AddRigOptions(app, o.rig);
  app.remove_option(app.get_option("--satellite"));  // --first-id/--satellites instead
  app.add_option("--satellites", o.satellites, "satellites served by this one process")
      ->capture_default_str()->check(CLI::Range(1U, 1000U));
  app.add_option("--first-id", o.first_id, "the first satellite's id (the @key of its samples)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seconds", o.seconds, "how long the loop runs [s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("-s,--scenario", o.scenario_file, "scenario YAML")->capture_default_str();
}

/// The participant of `name`: the rig's (EffectiveParticipant), in every satellite's
/// partition (SatellitePartition(first_id), then more_partitions).
inline dds::ParticipantOptions MultisatParticipant(const MultisatOptions& o, const std::string& name) {
  dds::RigOptions rig = o.rig;
  rig.satellite_id = o.first_id;
  dds::ParticipantOptions p = dds::EffectiveParticipant(rig, name);
  for (std::uint32_t i = 1; i < o.satellites; ++i) {
    p.more_partitions.push_back(dds::SatellitePartition(o.first_id + i));
  }
  return p;
}

/// One reader of a topic keyed by satellite_id for satellites first..first + count - 1: each
/// sample is admitted at the boundary as its own satellite's (dds::Admit, one sequence gate per
/// satellite) and stored in that satellite's LatestSlot; a sample of any other id is rejected
/// and counted (foreign()). Requested-deadline misses are counted per satellite.
template <typename PubSubT, typename Value>
class SatelliteDemux {
 public:
  using Sample = typename PubSubT::type;
  using Convert = Value (*)(const Sample&, std::int64_t rx_mono_ns);

  SatelliteDemux(dds::Participant& participant, const std::string& topic,
                 const std::string& profile, dds::SatelliteRange satellites, Convert convert)
      : range_(satellites),
        convert_(convert),
        slots_(std::make_unique<Slot[]>(satellites.count)),
        faults_(topic),
        reader_(participant, topic, profile, satellites,
                [this](const Sample& s, const dds::fdds::SampleInfo& info, std::int64_t rx_ns) {
                  OnSample(s, info, rx_ns);
                }) {}

  std::uint32_t count() const noexcept { return range_.count; }
  /// Satellite index i in [0, count()): the newest admitted value.
  const dds::LatestSlot<Value>& latest(std::uint32_t i) const noexcept { return slots_[i].latest; }
  /// Samples admitted for satellite index i.
  std::uint64_t admitted(std::uint32_t i) const noexcept {
    return slots_[i].admitted.load(std::memory_order_relaxed);
  }
  /// Requested-deadline misses of satellite index i (with or without a writer matched).
  std::uint64_t deadline_misses(std::uint32_t i) const noexcept {
    return reader_.satellite_deadline_misses(range_.first + i);
  }
  /// Samples whose satellite_id is none of ours (also counted as kWrongSatellite).
  std::uint64_t foreign() const noexcept { return foreign_.load(std::memory_order_relaxed); }
  const dds::FaultCounters& faults() const noexcept { return faults_; }
  /// Requested-deadline misses of all our satellites while a writer was matched.
  std::uint64_t matched_deadline_misses() const noexcept { return reader_.deadline_misses(); }
  int matched() const noexcept { return reader_.matched(); }
  std::int64_t deadline_ns() const { return reader_.deadline_ns(); }

 private:
  struct Slot {
    dds::LatestSlot<Value> latest;
    dds::SequenceGate gate;  // the listener thread's own
    std::atomic<std::uint64_t> admitted{0};
  };

  void OnSample(const Sample& s, const dds::fdds::SampleInfo& info, std::int64_t rx_ns) noexcept {
    const std::uint32_t id = s.satellite_id();
    if (id < range_.first || id - range_.first >= range_.count) {
      foreign_.fetch_add(1, std::memory_order_relaxed);
      faults_.Count(dds::SampleFault::kWrongSatellite);
      return;
    }
    Slot& slot = slots_[id - range_.first];
    if (!dds::Admit(s, info, id, slot.gate, faults_)) return;
    slot.latest.Store(convert_(s, rx_ns));
    slot.admitted.fetch_add(1, std::memory_order_relaxed);
  }

  dds::SatelliteRange range_;
  Convert convert_;
  std::unique_ptr<Slot[]> slots_;
  dds::FaultCounters faults_;
  std::atomic<std::uint64_t> foreign_{0};
  // Last: its listener uses everything above, and it is destroyed (stopping the listener) first.
  dds::Reader<PubSubT> reader_;
};

/// Polls `matched` until true (set-up only); throws dds::DiscoveryTimeout naming `what` after
/// o.rig.discovery_timeout_s. False when a stop was requested first.
inline bool WaitForPeer(const MultisatOptions& o, const std::function<bool()>& matched,
                        const std::string& what) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration<double>(o.rig.discovery_timeout_s);
  while (!matched()) {
    if (rt::StopRequested().load()) return false;
    if (std::chrono::steady_clock::now() > end) {
      throw dds::DiscoveryTimeout("no " + what + " appeared on DDS domain " +
                                  std::to_string(o.rig.participant.domain_id) + " within " +
                                  std::to_string(o.rig.discovery_timeout_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// This process's CPU time (user + system) [s] and peak resident memory [KiB] (getrusage).
inline nlohmann::json ProcessUsageJson() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return {{"cpu_s", seconds(usage.ru_utime) + seconds(usage.ru_stime)},
          {"max_rss_kib", usage.ru_maxrss}};
}

}  // namespace adcs::multisat
