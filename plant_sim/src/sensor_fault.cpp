#include "adcs/plant/sensor_fault.h"

#include <Eigen/Geometry>
#include <limits>

namespace adcs::plant {
namespace {

// q_IB followed by a body-frame rotation by the rotation vector phi_B [rad].
QuatXyzw RotateInBody(const QuatXyzw& q_IB, const Eigen::Vector3d& phi_B) {
  const double angle = phi_B.norm();
  if (angle == 0.0) return q_IB;
  const Eigen::Quaterniond dq(Eigen::AngleAxisd(angle, phi_B / angle));
  return FromEigen((ToEigen(q_IB) * dq).normalized());
}

}  // namespace

SensorSample SensorFaultInjector::Apply(double t_s, const QuatXyzw& q_IB,
                                        const Eigen::Vector3d& w_IB_B) noexcept {
  SensorSample out{q_IB, w_IB_B, true, true, false, false, false};
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const SensorFault& f = faults_[i];
    if (!f.Active(t_s)) continue;
    const bool attitude = f.channel == SensorChannel::kAttitude;
    switch (f.kind) {
      case SensorFaultKind::kNan:
        if (attitude) {
          out.q_IB.setConstant(kNan);
          out.attitude_invalid = true;
        } else {
          out.w_IB_B.setConstant(kNan);
          out.rate_invalid = true;
        }
        break;
      case SensorFaultKind::kFrozen:
        if (!have_last_) continue;
        if (attitude) out.q_IB = last_q_IB_; else out.w_IB_B = last_w_IB_B_;
        break;
      case SensorFaultKind::kSpike:
        if (spiked_[i]) continue;
        spiked_[i] = true;
        [[fallthrough]];
      case SensorFaultKind::kBias:
        if (attitude) out.q_IB = RotateInBody(out.q_IB, f.value_B); else out.w_IB_B += f.value_B;
        break;
      case SensorFaultKind::kDropout:
        if (attitude) out.attitude_published = false; else out.rate_published = false;
        break;
    }
    out.corrupted = true;
  }
  if (out.corrupted) ++corrupted_;
  if (out.invalid()) ++invalid_;
  // What a frozen sensor repeats: the last value it sent before its window.
  if (out.attitude_published && !out.corrupted) last_q_IB_ = out.q_IB;
  if (out.rate_published && !out.corrupted) last_w_IB_B_ = out.w_IB_B;
  have_last_ = have_last_ || !out.corrupted;
  return out;
}

}  // namespace adcs::plant
