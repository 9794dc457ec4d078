#pragma once
/// @file
/// What every law needs besides its gains: the controller's inertia model, the reference, the
/// sign convention, the switching function, the control period and the fractional operators.

#include <Eigen/Core>

#include "adcs/control/attitude_law.h"
#include "adcs/control/fractional/fractional_operator.h"
#include "adcs/control/sliding_mode.h"

namespace adcs::control {

struct LawSetup {
  /// The controller's model of the inertia, J0 in B [kg m²]; never the perturbed plant's.
  Eigen::Matrix3d J_B{Eigen::Vector3d(50.0, 75.0, 100.0).asDiagonal()};
  Reference reference;
  SignConvention convention{SignConvention::kConsistent};
  SwitchingFunction switching;
  /// The period of Update calls [s]; the fractional operators sample at it.
  double control_period_s{0.001};
  /// Used by the PD^β laws only.
  FractionalConfig fractional;
};

}  // namespace adcs::control
