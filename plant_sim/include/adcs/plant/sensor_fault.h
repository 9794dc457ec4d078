#pragma once
/// @file
/// Sensor faults injected at plant_sim's output (scenario key `sensor_faults`; the fault
/// campaign, deploy/faults/). Each fault changes the samples of one channel whose instant t
/// lies in [start_s, start_s + duration_s):
///   nan      every component NaN (invalid: a controller must reject it);
///   frozen   the last value before the window, repeated (with new seq and stamp);
///   spike    the first sample of the window only: attitude rotated by `value_B` (a rotation
///            vector [rad], body frame), or `value_B` [rad/s] added to the rate;
///   bias     every sample of the window, as spike;
///   dropout  no sample published at all.
/// The true state is never changed: the plant integrates on, only what it reports is wrong.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "adcs/common/quaternion.h"

namespace adcs::plant {

enum class SensorFaultKind { kNan, kFrozen, kSpike, kBias, kDropout };
enum class SensorChannel { kAttitude, kBodyRate };

struct SensorFault {
  SensorFaultKind kind{SensorFaultKind::kNan};
  SensorChannel channel{SensorChannel::kAttitude};
  double start_s{0.0};
  double duration_s{0.0};
  Eigen::Vector3d value_B{Eigen::Vector3d::Zero()};  ///< spike, bias [rad] or [rad/s]
  bool Active(double t_s) const { return t_s >= start_s && t_s < start_s + duration_s; }
};

/// One sensor sample as published: attitude and rate, and whether each goes out at all.
struct SensorSample {
  QuatXyzw q_IB{0.0, 0.0, 0.0, 1.0};
  Eigen::Vector3d w_IB_B{Eigen::Vector3d::Zero()};
  bool attitude_published{true};
  bool rate_published{true};
  bool corrupted{false};          ///< some fault changed or withheld this sample
  bool attitude_invalid{false};   ///< its attitude is a value no controller may use (NaN)
  bool rate_invalid{false};       ///< its rate is, likewise
  bool invalid() const { return attitude_invalid || rate_invalid; }
};

/// Applies the faults to the true sample at instant t_s [s], in order. Keeps the last values
/// sent (for `frozen`). No allocation.
class SensorFaultInjector {
 public:
  explicit SensorFaultInjector(std::vector<SensorFault> faults) : faults_(std::move(faults)) {}

  SensorSample Apply(double t_s, const QuatXyzw& q_IB, const Eigen::Vector3d& w_IB_B) noexcept;

  bool empty() const { return faults_.empty(); }
  std::uint64_t corrupted_samples() const { return corrupted_; }
  std::uint64_t invalid_samples() const { return invalid_; }

 private:
  std::vector<SensorFault> faults_;
  std::vector<bool> spiked_ = std::vector<bool>(faults_.size(), false);
  QuatXyzw last_q_IB_{0.0, 0.0, 0.0, 1.0};
  Eigen::Vector3d last_w_IB_B_{Eigen::Vector3d::Zero()};
  bool have_last_{false};
  std::uint64_t corrupted_{0};
  std::uint64_t invalid_{0};
};

}  // namespace adcs::plant
