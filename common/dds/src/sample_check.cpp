#include "adcs/dds/sample_check.h"

#include <spdlog/spdlog.h>

#include <cmath>

namespace adcs::dds {
namespace {

template <std::size_t N>
bool AllFinite(const std::array<double, N>& values) {
  for (const double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// kNone when q is within kUnitQuaternionTolerance of unit norm (q finite).
SampleFault CheckUnitNorm(const std::array<double, 4>& q) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::abs(norm - 1.0) > kUnitQuaternionTolerance ? SampleFault::kNotUnitQuaternion
                                                         : SampleFault::kNone;
}

}  // namespace

std::string_view Describe(SampleFault fault) {
  switch (fault) {
    case SampleFault::kNone:
      return "valid";
    case SampleFault::kWrongSatellite:
      return "wrong satellite id";
    case SampleFault::kNonFinite:
      return "NaN/Inf value";
    case SampleFault::kNotUnitQuaternion:
      return "quaternion far from unit norm";
    case SampleFault::kStaleSequence:
      return "stale or repeated sequence number";
    case SampleFault::kCount:
      break;
  }
  return "unknown";
}

SampleFault SequenceGate::Accept(std::uint64_t seq,
                                 const eprosima::fastdds::dds::InstanceHandle_t& writer) noexcept {
  if (seq == 0) return SampleFault::kStaleSequence;
  Entry* entry = nullptr;
  Entry* oldest = &entries_[0];
  for (Entry& e : entries_) {
    if (e.used != 0 && e.writer == writer) {
      entry = &e;
      break;
    }
    if (e.used < oldest->used) oldest = &e;
  }
  if (entry != nullptr && seq <= entry->last_seq) return SampleFault::kStaleSequence;
  if (entry == nullptr) {  // a writer not remembered starts its own sequence
    entry = oldest;        // a free entry, else the longest unused
    entry->writer = writer;
  }
  entry->last_seq = seq;
  entry->used = ++uses_;
  last_seq_ = seq;
  return SampleFault::kNone;
}

SampleFault CheckContent(const adcs::msg::Attitude& s, std::uint32_t satellite_id) noexcept {
  if (s.satellite_id() != satellite_id) return SampleFault::kWrongSatellite;
  if (!AllFinite(s.q_IB()) || !std::isfinite(s.sim_time_s())) return SampleFault::kNonFinite;
  return CheckUnitNorm(s.q_IB());
}

SampleFault CheckContent(const adcs::msg::BodyRate& s, std::uint32_t satellite_id) noexcept {
  if (s.satellite_id() != satellite_id) return SampleFault::kWrongSatellite;
  if (!AllFinite(s.w_IB_B()) || !std::isfinite(s.sim_time_s())) return SampleFault::kNonFinite;
  return SampleFault::kNone;
}

SampleFault CheckContent(const adcs::msg::SensorSet& s, std::uint32_t satellite_id) noexcept {
  if (s.satellite_id() != satellite_id) return SampleFault::kWrongSatellite;
  if (!AllFinite(s.q_IB()) || !AllFinite(s.w_IB_B()) || !AllFinite(s.h_w_B()) ||
      !std::isfinite(s.sim_time_s())) {
    return SampleFault::kNonFinite;
  }
  return CheckUnitNorm(s.q_IB());
}

SampleFault CheckContent(const adcs::msg::WheelTelemetry& s, std::uint32_t satellite_id) noexcept {
  if (s.satellite_id() != satellite_id) return SampleFault::kWrongSatellite;
  for (const auto& w : s.wheels()) {
    // Temperature may be NaN (not measured); the quantities the law uses may not.
    if (!std::isfinite(w.speed_radps()) || !std::isfinite(w.momentum_nms()) ||
        !std::isfinite(w.applied_torque_nm())) {
      return SampleFault::kNonFinite;
    }
  }
  return SampleFault::kNone;
}

SampleFault CheckContent(const adcs::msg::WheelTorqueCommand& s,
                         std::uint32_t satellite_id) noexcept {
  if (s.satellite_id() != satellite_id) return SampleFault::kWrongSatellite;
  if (!AllFinite(s.wheel_torque_cmd_nm())) return SampleFault::kNonFinite;
  return SampleFault::kNone;
}

std::uint64_t FaultCounters::total() const noexcept {
  std::uint64_t sum = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) sum += counts_[i].load(std::memory_order_relaxed);
  return sum;
}

void FaultCounters::ReportChanges() {
  for (std::size_t i = 1; i < counts_.size(); ++i) {
    const std::uint64_t now = counts_[i].load(std::memory_order_relaxed);
    if (now != reported_[i]) {
      spdlog::warn("{}: rejected {} sample(s) ({}), {} in total", topic_, now - reported_[i],
                   Describe(static_cast<SampleFault>(i)), now);
      reported_[i] = now;
    }
  }
}

}  // namespace adcs::dds
