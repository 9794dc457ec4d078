#pragma once
/// @file
/// The state of eq. (9) as one fixed-size vector with named views, so that RK4 can add states.

#include <Eigen/Core>

#include "adcs/common/quaternion.h"

namespace adcs::plant {

/// x = [ω_IB_B (3) rad/s, q_IB scalar last (4), h_w_B (3) N m s, ḣ_w_B (3) N m].
/// ḣ_w is the torque the wheels' motors apply to the rotors; the body feels T_c = −ḣ_w (eq. 6).
class PlantState {
 public:
  using Vector = Eigen::Matrix<double, 13, 1>;

  PlantState() { x_.setZero(); x_(6) = 1.0; }
  explicit PlantState(const Vector& x) : x_(x) {}
  PlantState(const Eigen::Vector3d& w_IB_B, const QuatXyzw& q_IB, const Eigen::Vector3d& h_w_B,
             const Eigen::Vector3d& hdot_w_B) {
    x_ << w_IB_B, q_IB, h_w_B, hdot_w_B;
  }

  /// Body rate relative to I, expressed in B [rad/s].
  auto w_IB_B() const { return x_.segment<3>(0); }
  auto w_IB_B() { return x_.segment<3>(0); }
  /// Attitude, scalar last; maps B vectors into I.
  auto q_IB() const { return x_.segment<4>(3); }
  auto q_IB() { return x_.segment<4>(3); }
  /// Wheel momentum, expressed in B [N m s].
  auto h_w_B() const { return x_.segment<3>(7); }
  auto h_w_B() { return x_.segment<3>(7); }
  /// Wheel torque ḣ_w on the rotors, expressed in B [N m].
  auto hdot_w_B() const { return x_.segment<3>(10); }
  auto hdot_w_B() { return x_.segment<3>(10); }

  const Vector& vector() const { return x_; }
  Vector& vector() { return x_; }

 private:
  Vector x_;
};

}  // namespace adcs::plant
