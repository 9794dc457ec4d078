#pragma once
/// @file
/// Physical parameters of the satellite and its three reaction wheels (Table 1).

#include <Eigen/Core>

namespace adcs::plant {

/// The satellite with three reaction wheels aligned with the body axes B.
struct PlantParams {
  /// Nominal inertia J0 about the centre of mass, expressed in B [kg m²] (Table 1).
  Eigen::Matrix3d J0_B{Eigen::Vector3d(50.0, 75.0, 100.0).asDiagonal()};
  /// Wheel torque time constant τw [s] (eq. 5).
  double wheel_time_constant_s{0.1};
  /// Limit on the commanded wheel torque T_w, applied before the lag [N m].
  double wheel_torque_limit_nm{1.0};
  /// Rotor inertia of one wheel about its spin axis [kg m²]. Only used to report wheel speed;
  /// it does not enter eq. (9) (see controller/README.md, "Decisions").
  double wheel_rotor_inertia_kgm2{0.7259e-4};
};

}  // namespace adcs::plant
