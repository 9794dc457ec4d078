#pragma once
/// @file
/// The controller's input in lockstep: adcs/sensor_set (attitude, body rate and wheel momenta of
/// one plant step in one sample), admitted like every input (adcs/dds/input.h: satellite,
/// NaN/Inf, unit norm, sequence per writer) and handed to the law on the listener thread;
/// rejected ones are counted, never used.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "adcs/dds/input.h"
#include "adcs/idl/topics.h"
#include "sensor_inputs.h"

namespace adcs::controller {

/// One sensor set, split as the realtime loop sees its three inputs.
struct MeasuredSet {
  MeasuredAttitude attitude;
  MeasuredRate rate;
  MeasuredWheels wheels;
};

/// The set split into its three inputs, received at rx_ns.
MeasuredSet SetOf(const adcs::msg::SensorSet& s, std::int64_t rx_ns);

class LockstepInput {
 public:
  /// Called on the listener thread with each accepted set.
  using OnSet = std::function<void(const MeasuredSet&)>;

  LockstepInput(dds::Participant& participant, std::uint32_t satellite_id, OnSet on_set);

  bool AllMatched() const { return input_.matched() > 0; }
  /// "sensor set 1" (for the discovery-timeout message).
  std::string MatchSummary() const;
  std::uint64_t deadline_misses() const { return input_.deadline_misses(); }
  std::uint64_t foreign_deadline_misses() const { return input_.foreign_deadline_misses(); }
  std::uint64_t handovers() const { return input_.handovers(); }
  int writers_matched_total() const { return input_.writers_matched_total(); }
  void ReportChanges() { input_.ReportChanges(); }
  /// The rejection counter, with its key in the controller's stats JSON.
  std::array<std::pair<const char*, dds::FaultCounters*>, 1> fault_counters() {
    return {{{"sensor_set", &input_.faults()}}};
  }

 private:
  dds::Input<adcs::msg::SensorSetPubSubType, MeasuredSet, dds::CallbackSink<MeasuredSet>> input_;
};

}  // namespace adcs::controller
