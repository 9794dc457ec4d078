#pragma once
/// @file
/// The one interface every attitude law implements, so that the offline simulator, the tuner
/// and the real-time controller process run the same code. See controller/SIGNS.md.

#include <Eigen/Core>
#include <string_view>

#include "adcs/common/quaternion.h"

namespace adcs::control {

/// What the controller measures once per control period.
struct ControlInput {
  /// Measured attitude, scalar last; maps B vectors into I.
  QuatXyzw q_IB{0.0, 0.0, 0.0, 1.0};
  /// Measured body rate relative to I, expressed in B [rad/s].
  Eigen::Vector3d w_IB_B{Eigen::Vector3d::Zero()};
  /// Wheel momentum, expressed in B [N m s].
  Eigen::Vector3d h_w_B{Eigen::Vector3d::Zero()};
};

/// The desired attitude: reference frame R relative to I, and its rate (paper: constant).
struct Reference {
  QuatXyzw q_IR{0.0, 0.0, 0.0, 1.0};
  /// Reference rate relative to I, expressed in B [rad/s].
  Eigen::Vector3d w_IR_B{Eigen::Vector3d::Zero()};
};

/// What one control period produces.
struct ControlOutput {
  /// Torque command for the three wheel motors T_w, in B, before the wheel limit [N m].
  Eigen::Vector3d wheel_torque_cmd_nm{Eigen::Vector3d::Zero()};
  /// The law's T_control: the torque it asks the body to feel [N m], in B.
  Eigen::Vector3d body_torque_demand_nm{Eigen::Vector3d::Zero()};
  /// The sliding variable S (eqs. 12, 20), for logging and metrics.
  Eigen::Vector3d sliding_variable{Eigen::Vector3d::Zero()};
  /// Vector part of the error quaternion q_e and the rate error ω_e [rad/s], in B.
  Eigen::Vector3d q_e{Eigen::Vector3d::Zero()};
  Eigen::Vector3d w_e_radps{Eigen::Vector3d::Zero()};
};

/// A sliding-mode attitude law, stepped once per control period of a fixed length set at
/// construction. Update never allocates, locks or throws; Reset returns to the initial state.
class AttitudeLaw {
 public:
  virtual ~AttitudeLaw() = default;
  AttitudeLaw(const AttitudeLaw&) = delete;
  AttitudeLaw& operator=(const AttitudeLaw&) = delete;

  /// One control period: measurement in, wheel command out. Input must be finite (the
  /// process boundary validates it).
  virtual ControlOutput Update(const ControlInput& in) noexcept = 0;

  /// Forgets all memory (fractional operators), as at t = 0.
  virtual void Reset() noexcept = 0;

  /// The law's short name, e.g. "pd_smc".
  virtual std::string_view name() const noexcept = 0;

 protected:
  AttitudeLaw() = default;
};

}  // namespace adcs::control
