#pragma once
/// @file
/// The tracking error in adcs-hil's sign convention (controller/SIGNS.md): body B relative to
/// the reference R. q_RB = q_IR⁻¹ ⊗ q_IB, q_e its vector part, ω_e = ω_IB − ω_IR (in B).
/// With this choice q̇_e = ½ Q_e ω_e (eq. 16) holds for a constant reference.

#include <Eigen/Core>

#include "adcs/common/quaternion.h"

namespace adcs {

struct AttitudeError {
  /// Vector part of q_RB (scalar last in q_RB) [-].
  Eigen::Vector3d q_e{Eigen::Vector3d::Zero()};
  /// Scalar part of q_RB [-]; the laws assume q_e4 > 0 (no shortest-path flip, as the paper).
  double q_e4{1.0};
  /// Rate error ω_IB_B − ω_IR_B [rad/s].
  Eigen::Vector3d w_e_radps{Eigen::Vector3d::Zero()};
};

/// Error of the attitude q_IB and rate w_IB_B [rad/s] relative to the reference q_IR, w_IR_B.
inline AttitudeError ComputeAttitudeError(const QuatXyzw& q_IB, const Eigen::Vector3d& w_IB_B,
                                          const QuatXyzw& q_IR, const Eigen::Vector3d& w_IR_B) {
  const Eigen::Quaterniond q_RB = ToEigen(q_IR).conjugate() * ToEigen(q_IB);
  return {q_RB.vec(), q_RB.w(), w_IB_B - w_IR_B};
}

/// Q_e = q_e4 I + [q_e×] of eq. (16).
inline Eigen::Matrix3d ErrorKinematicsMatrix(const Eigen::Vector3d& q_e, double q_e4) {
  return q_e4 * Eigen::Matrix3d::Identity() + Skew(q_e);
}

}  // namespace adcs
