#pragma once
/// @file
/// Quaternions in adcs-hil: Hamilton product, and stored and exchanged **scalar last**
/// `[x, y, z, w]`, as in the paper (eqs. 4, 10) and in every IDL type. `q_IB` maps vectors
/// expressed in the body frame B into the inertial frame I. Mind that Eigen's Quaterniond
/// constructor takes w first; convert only through the helpers below. See common/CONVENTIONS.md.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace adcs {

/// A quaternion stored scalar last: [x, y, z, w].
using QuatXyzw = Eigen::Vector4d;

/// Eigen quaternion from a scalar-last vector. No normalisation.
inline Eigen::Quaterniond ToEigen(const QuatXyzw& q) { return {q.w(), q.x(), q.y(), q.z()}; }

/// Scalar-last vector from an Eigen quaternion.
inline QuatXyzw FromEigen(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

/// The cross-product matrix: Skew(a) * b == a.cross(b) (eq. 2).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

/// Kinematics of eq. (4): the time derivative of q_IB [1/s] for the body rate w_IB_B [rad/s]:
/// q̇ = ½ q ⊗ [ω; 0], i.e. q̇_v = ½(q4 ω − ω × q_v), q̇4 = −½ ωᵀ q_v.
inline QuatXyzw QuaternionRate(const QuatXyzw& q_IB, const Eigen::Vector3d& w_IB_B) {
  const Eigen::Vector3d qv = q_IB.head<3>();
  QuatXyzw qdot;
  qdot.head<3>() = 0.5 * (q_IB.w() * w_IB_B - w_IB_B.cross(qv));
  qdot.w() = -0.5 * w_IB_B.dot(qv);
  return qdot;
}

}  // namespace adcs
