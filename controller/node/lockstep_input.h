#pragma once
/// @file
/// The controller's input in lockstep: one reader of adcs/sensor_set (attitude, body rate and
/// wheel momenta of one plant step in one sample). Its listener validates each sample like
/// SensorInputs does (satellite, NaN/Inf, unit norm, sequence per writer) and hands the
/// accepted one to the law on the listener thread; rejected ones are counted, never used.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/sample_check.h"
#include "adcs/idl/topics.h"
#include "sensor_inputs.h"

namespace adcs::controller {

class LockstepInput {
 public:
  /// Called on the listener thread with each accepted set, split as the realtime loop sees it.
  using OnSet = std::function<void(const MeasuredAttitude&, const MeasuredRate&, const MeasuredWheels&)>;

  LockstepInput(dds::Participant& participant, std::uint32_t satellite_id, OnSet on_set);

  bool AllMatched() const { return reader_.matched() > 0; }
  /// "sensor set 1" (for the discovery-timeout message).
  std::string MatchSummary() const;
  std::uint64_t deadline_misses() const { return reader_.deadline_misses(); }
  /// The rejection counter, with its key in the controller's stats JSON.
  std::array<std::pair<const char*, dds::FaultCounters*>, 1> fault_counters() {
    return {{{"sensor_set", &faults_}}};
  }

 private:
  void OnSample(const adcs::msg::SensorSet& s, const dds::fdds::SampleInfo& info,
                std::int64_t rx_ns);

  std::uint32_t satellite_id_;
  OnSet on_set_;
  dds::FaultCounters faults_{idl::kSensorSetTopic};
  dds::SequenceGate gate_;
  dds::Reader<adcs::msg::SensorSetPubSubType> reader_;
};

}  // namespace adcs::controller
