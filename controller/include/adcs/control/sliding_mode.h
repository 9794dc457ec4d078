#pragma once
/// @file
/// Pieces every sliding-mode law here shares: the sign convention, the switching function and
/// the tracking error with the gyroscopic term. See controller/SIGNS.md for the derivation.

#include <Eigen/Core>

#include "adcs/common/attitude_error.h"
#include "adcs/control/attitude_law.h"

namespace adcs::control {

/// Which reading of the paper's signs (controller/README.md, "Decisions"; controller/SIGNS.md).
enum class SignConvention {
  /// q_e = vec(q_IR⁻¹ ⊗ q_IB), ω_e = ω_IB − ω_IR, T_w = −T_control: Ṡ equals the reaching law.
  kConsistent,
  /// Eqs. (10), (11), (19) as printed: q_e = vec(q_s⁻¹ ⊗ q_r), ω_e = ω_r − ω_s, T_w = T_control.
  kPaperLiteral,
};

/// sgn(S), or sat(S/φ) with a boundary layer of width φ > 0.
enum class SwitchingKind { kSign, kSaturation };

struct SwitchingFunction {
  SwitchingKind kind{SwitchingKind::kSign};
  double boundary_layer{0.1};  ///< φ, in the units of S

  /// Element-wise sgn(S) (sgn(0) = 0) or clamp(S/φ, −1, 1).
  Eigen::Vector3d operator()(const Eigen::Vector3d& S) const;
};

/// The error and the model terms a law needs, in the chosen convention.
struct LawTerms {
  Eigen::Vector3d q_e{Eigen::Vector3d::Zero()};
  Eigen::Vector3d w_e{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d Q_e{Eigen::Matrix3d::Identity()};  ///< eq. (16)
  /// The gyroscopic compensation of u_eq (eqs. 17, 23): ω × (Jω + h_w) with ω the body rate in
  /// the consistent convention (= the paper's ω_e term when ω_r = 0), ω_e × (Jω_e + h_w)
  /// literally in kPaperLiteral.
  Eigen::Vector3d gyroscopic_nm{Eigen::Vector3d::Zero()};
};

LawTerms ComputeLawTerms(const ControlInput& in, const Reference& ref, const Eigen::Matrix3d& J_B,
                         SignConvention convention);

/// The wheel command that makes the body feel T_control: −T_control (consistent) or
/// T_control (literal).
Eigen::Vector3d WheelCommandFor(const Eigen::Vector3d& body_torque_demand_nm,
                                SignConvention convention);

/// |S|^α ⊙ switch(S), the power-rate term of eqs. (26), (28).
Eigen::Vector3d PowerRateTerm(const Eigen::Vector3d& S, double alpha,
                              const SwitchingFunction& switching);

}  // namespace adcs::control
