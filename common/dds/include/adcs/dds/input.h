#pragma once
/// @file
/// One input of a rig process: a reader of one topic whose listener admits each sample at the
/// process boundary (Admit: satellite, NaN/Inf, unit norm, then the sequence gate per writer),
/// counts the rejected ones, converts an admitted one to the value its loop uses and stores
/// it in a slot: LatestSlot (a realtime loop reads it lock-free), HandoverSlot (a lockstep step
/// also waits for it), WakingSlot (and the loop is woken at once) or CallbackSink (the value
/// is handed on, on the listener thread).

#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>

#include <spdlog/spdlog.h>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/handover_slot.h"
#include "adcs/dds/latest_slot.h"
#include "adcs/dds/sample_check.h"
#include "adcs/rt/loop_wakeup.h"

namespace adcs::dds {

/// A LatestSlot that notifies a loop after each store.
template <typename T>
class WakingSlot {
 public:
  explicit WakingSlot(rt::LoopWakeup& wakeup) : wakeup_(wakeup) {}
  void Store(const T& value) noexcept {
    slot_.Store(value);
    wakeup_.Notify();
  }
  const LatestSlot<T>& latest() const { return slot_; }

 private:
  LatestSlot<T> slot_;
  rt::LoopWakeup& wakeup_;
};

/// Hands each value to a callback on the listener thread (lockstep: the step runs there).
template <typename T>
class CallbackSink {
 public:
  explicit CallbackSink(std::function<void(const T&)> on_value) : on_value_(std::move(on_value)) {}
  void Store(const T& value) { on_value_(value); }

 private:
  std::function<void(const T&)> on_value_;
};

template <typename PubSubT, typename Value, typename Slot = LatestSlot<Value>>
class Input {
 public:
  using Sample = typename PubSubT::type;
  /// The loop's value of an admitted sample received at rx_mono_ns (CLOCK_MONOTONIC here).
  using Convert = Value (*)(const Sample&, std::int64_t rx_mono_ns);

  /// @param profile    data_reader profile of the QoS file.
  /// @param slot_args  the slot's constructor arguments (WakingSlot: the wakeup, which must
  ///                   outlive this input; CallbackSink: the callback).
  template <typename... SlotArgs>
  Input(Participant& participant, const std::string& topic, const std::string& profile,
        std::uint32_t satellite_id, Convert convert, SlotArgs&&... slot_args)
      : satellite_id_(satellite_id),
        convert_(convert),
        slot_(std::forward<SlotArgs>(slot_args)...),
        faults_(topic),
        reader_(participant, topic, profile, satellite_id,
                [this](const Sample& s, const fdds::SampleInfo& info, std::int64_t rx_ns) {
                  if (Admit(s, info, satellite_id_, gate_, faults_)) slot_.Store(convert_(s, rx_ns));
                }) {}

  Slot& slot() { return slot_; }
  /// The newest admitted value, for a loop that reads it without waiting.
  const LatestSlot<Value>& latest() const
    requires(!std::is_same_v<Slot, CallbackSink<Value>>)
  {
    if constexpr (std::is_same_v<Slot, LatestSlot<Value>>) {
      return slot_;
    } else {
      return slot_.latest();
    }
  }

  int matched() const { return reader_.matched(); }
  /// Requested-deadline misses of this satellite's instance while a writer was matched.
  std::uint64_t deadline_misses() const { return reader_.deadline_misses(); }
  /// Deadline misses of other satellites' instances (seen once, rejected, then quiet): counted
  /// apart, so a stranger's few samples cannot put the loop into safe mode for the rest of the run.
  std::uint64_t foreign_deadline_misses() const { return reader_.foreign_misses(); }
  /// The requested deadline of the profile [ns]: data older than this is stale.
  std::int64_t deadline_ns() const { return reader_.deadline_ns(); }
  FaultCounters& faults() { return faults_; }
  const FaultCounters& faults() const { return faults_; }
  /// Ownership handovers seen: the writer of our satellite's admitted stream changed (the
  /// owner missed its deadline or left and another took over, or a stronger one came).
  std::uint64_t handovers() const { return reader_.writer_changes(); }
  /// Writers matched since the start; on an EXCLUSIVE topic all but the owner are ignored.
  int writers_matched_total() const { return reader_.matched_total(); }

  /// Logs what changed since the previous call: rejections (FaultCounters::ReportChanges),
  /// handovers, and writers beyond the first. Call from one non-RT thread, at most once a
  /// second (the rate limit).
  void ReportChanges() {
    faults_.ReportChanges();
    if (const std::uint64_t h = handovers(); h != reported_handovers_) {
      spdlog::warn("{}: the samples used now come from another writer (ownership handover {}; "
                   "{} writer(s) matched so far)", faults_.topic(), h, writers_matched_total());
      reported_handovers_ = h;
    }
    if (const int w = writers_matched_total(); w > reported_writers_) {
      if (w > 1 && reader_.exclusive()) {
        spdlog::warn("{}: {} writers matched so far; exclusive ownership: only the strongest "
                     "alive writer's samples are used, the others are ignored", faults_.topic(), w);
      } else if (w > 1) {  // lockstep: several satellites' writers on one domain
        spdlog::info("{}: {} writers matched so far; shared ownership: each sample is used "
                     "once it passes the checks (satellite, seq)", faults_.topic(), w);
      }
      reported_writers_ = w;
    }
  }

 private:
  std::uint32_t satellite_id_;
  Convert convert_;
  Slot slot_;
  FaultCounters faults_;
  SequenceGate gate_;
  std::uint64_t reported_handovers_{0};  // ReportChanges' thread only
  int reported_writers_{0};
  // Last: its listener uses everything above, and it is destroyed (stopping the listener) first.
  Reader<PubSubT> reader_;
};

}  // namespace adcs::dds
