#pragma once
/// @file
/// Validation of every incoming sample at the process boundary, before it can reach a law or a
/// plant: wrong satellite, NaN/Inf, quaternion far from unit norm, stale or repeated sequence
/// number. A rejected sample is dropped and counted per reason; a non-RT thread logs the
/// counts at most once a second (FaultCounters::ReportChanges).

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

#include "adcs/idl/topics.h"

namespace adcs::dds {

/// Why a sample was rejected.
enum class SampleFault : std::uint8_t {
  kNone = 0,
  kWrongSatellite,      // satellite_id is not ours
  kNonFinite,           // NaN or Inf in a value
  kNotUnitQuaternion,   // | |q| - 1 | > kUnitQuaternionTolerance
  kStaleSequence,       // seq not newer than the last accepted one from the same writer
  kCount
};

/// "wrong satellite id", "NaN/Inf value", ...
std::string_view Describe(SampleFault fault);

/// Largest accepted | |q| − 1 | (the plant renormalises q every step, so a real sample is
/// within 1e-12; 1e-3 still flags a corrupted one).
inline constexpr double kUnitQuaternionTolerance = 1e-3;

/// Accepts strictly increasing sequence numbers per writer, remembering the last kWriters
/// writers: a writer seen before must go on from its own last seq, however many samples of
/// other writers came between (a stale or repeated seq interleaved with the owner's is
/// rejected); a writer not remembered (a restarted peer, a standby taking over) starts its own
/// sequence. seq 0 is never valid. Fixed size, no allocation.
class SequenceGate {
 public:
  static constexpr std::size_t kWriters = 4;
  /// kNone and remembers seq when it is newer than this writer's last; kStaleSequence
  /// otherwise. Call it last, after the other checks passed, so a rejected sample never
  /// advances the gate.
  SampleFault Accept(std::uint64_t seq, const eprosima::fastdds::dds::InstanceHandle_t& writer) noexcept;
  /// The last accepted seq (of whichever writer).
  std::uint64_t last() const noexcept { return last_seq_; }

 private:
  struct Entry {
    eprosima::fastdds::dds::InstanceHandle_t writer{};
    std::uint64_t last_seq{0};
    std::uint64_t used{0};  // when it last accepted (uses_), 0 = free
  };
  std::array<Entry, kWriters> entries_{};
  std::uint64_t uses_{0};
  std::uint64_t last_seq_{0};
};

/// The content checks of each topic (satellite, finiteness, unit norm); no sequence check.
SampleFault CheckContent(const adcs::msg::Attitude& s, std::uint32_t satellite_id) noexcept;
SampleFault CheckContent(const adcs::msg::BodyRate& s, std::uint32_t satellite_id) noexcept;
SampleFault CheckContent(const adcs::msg::SensorSet& s, std::uint32_t satellite_id) noexcept;
SampleFault CheckContent(const adcs::msg::WheelTelemetry& s, std::uint32_t satellite_id) noexcept;
SampleFault CheckContent(const adcs::msg::WheelTorqueCommand& s, std::uint32_t satellite_id) noexcept;

/// Rejection counts per reason, written by listener threads, read by anyone.
class FaultCounters {
 public:
  explicit FaultCounters(std::string topic) : topic_(std::move(topic)) {}
  void Count(SampleFault fault) noexcept {
    counts_[static_cast<std::size_t>(fault)].fetch_add(1, std::memory_order_relaxed);
  }
  std::uint64_t count(SampleFault fault) const noexcept {
    return counts_[static_cast<std::size_t>(fault)].load(std::memory_order_relaxed);
  }
  /// All rejections.
  std::uint64_t total() const noexcept;
  /// Logs (spdlog warn) the reasons whose count grew since the previous call, one line per
  /// reason. Call from one non-RT thread, at most once a second: that is the rate limit.
  void ReportChanges();
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  std::array<std::atomic<std::uint64_t>, static_cast<std::size_t>(SampleFault::kCount)> counts_{};
  std::array<std::uint64_t, static_cast<std::size_t>(SampleFault::kCount)> reported_{};
};

/// The whole boundary check of one received sample: content (CheckContent), then the sequence
/// gate, so a rejected sample never advances the gate. A rejection is counted in `faults`.
/// True when the sample may be used.
template <typename Sample>
bool Admit(const Sample& s, const eprosima::fastdds::dds::SampleInfo& info, std::uint32_t satellite_id,
           SequenceGate& gate, FaultCounters& faults) noexcept {
  SampleFault fault = CheckContent(s, satellite_id);
  if (fault == SampleFault::kNone) fault = gate.Accept(s.stamp().seq(), info.publication_handle);
  if (fault == SampleFault::kNone) return true;
  faults.Count(fault);
  return false;
}

}  // namespace adcs::dds
