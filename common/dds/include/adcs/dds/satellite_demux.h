#pragma once
/// @file
/// One reader for the satellites of a process that serves several (plant_sim and controller
/// with --satellites M): each sample admitted as its own satellite's and stored in that
/// satellite's latest-value slot.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/latest_slot.h"
#include "adcs/dds/sample_check.h"

namespace adcs::dds {

/// One reader of a topic keyed by satellite_id for satellites first..first + count - 1: each
/// sample is admitted at the boundary as its own satellite's (Admit, one sequence gate per
/// satellite) and stored in that satellite's LatestSlot; a sample of any other id is rejected
/// and counted (foreign()). Requested-deadline misses are counted per satellite.
template <typename PubSubT, typename Value>
class SatelliteDemux {
 public:
  using Sample = typename PubSubT::type;
  using Convert = Value (*)(const Sample&, std::int64_t rx_mono_ns);
  /// Called on the listener thread after each admitted sample was stored (lockstep: the law
  /// answers each sensor set; the plant wakes when every satellite answered).
  using OnAdmitted = std::function<void(std::uint32_t index, const Value&)>;

  SatelliteDemux(Participant& participant, const std::string& topic,
                 const std::string& profile, SatelliteRange satellites, Convert convert,
                 OnAdmitted on_admitted = {})
      : range_(satellites),
        convert_(convert),
        on_admitted_(std::move(on_admitted)),
        slots_(std::make_unique<Slot[]>(satellites.count)),
        faults_(topic),
        reader_(participant, topic, profile, satellites,
                [this](const Sample& s, const fdds::SampleInfo& info, std::int64_t rx_ns) {
                  OnSample(s, info, rx_ns);
                }) {}

  std::uint32_t count() const noexcept { return range_.count; }
  /// Satellite index i in [0, count()): the newest admitted value.
  const LatestSlot<Value>& latest(std::uint32_t i) const noexcept { return slots_[i].latest; }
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
  const FaultCounters& faults() const noexcept { return faults_; }
  /// Logs the rejections since the last call (FaultCounters::ReportChanges; once a second).
  void ReportChanges() { faults_.ReportChanges(); }
  /// Requested-deadline misses of all our satellites while a writer was matched.
  std::uint64_t matched_deadline_misses() const noexcept { return reader_.deadline_misses(); }
  int matched() const noexcept { return reader_.matched(); }
  std::int64_t deadline_ns() const { return reader_.deadline_ns(); }

 private:
  struct Slot {
    LatestSlot<Value> latest;
    SequenceGate gate;  // the listener thread's own
    std::atomic<std::uint64_t> admitted{0};
  };

  void OnSample(const Sample& s, const fdds::SampleInfo& info, std::int64_t rx_ns) noexcept {
    const std::uint32_t id = s.satellite_id();
    if (id < range_.first || id - range_.first >= range_.count) {
      foreign_.fetch_add(1, std::memory_order_relaxed);
      faults_.Count(SampleFault::kWrongSatellite);
      return;
    }
    Slot& slot = slots_[id - range_.first];
    if (!Admit(s, info, id, slot.gate, faults_)) return;
    const Value value = convert_(s, rx_ns);
    slot.latest.Store(value);
    slot.admitted.fetch_add(1, std::memory_order_relaxed);
    if (on_admitted_) on_admitted_(id - range_.first, value);
  }

  SatelliteRange range_;
  Convert convert_;
  OnAdmitted on_admitted_;
  std::unique_ptr<Slot[]> slots_;
  FaultCounters faults_;
  std::atomic<std::uint64_t> foreign_{0};
  // Last: its listener uses everything above, and it is destroyed (stopping the listener) first.
  Reader<PubSubT> reader_;
};

}  // namespace adcs::dds
