#pragma once
/// @file
/// Eq. (9)/(B.6): rigid satellite with three reaction wheels, integrated by fixed-step RK4.

#include <Eigen/Core>

#include "adcs/plant/plant_params.h"
#include "adcs/plant/plant_state.h"

namespace adcs::plant {

/// Inputs held constant over one integration step (zero-order hold).
struct PlantInputs {
  /// Commanded wheel torque T_w per wheel, expressed in B, before the limit [N m].
  Eigen::Vector3d wheel_torque_cmd_nm{Eigen::Vector3d::Zero()};
  /// External disturbance torque T_d on the body, expressed in B [N m].
  Eigen::Vector3d disturbance_torque_nm{Eigen::Vector3d::Zero()};
  /// The true inertia J about the centre of mass, expressed in B [kg m²] (Appendix B may
  /// perturb it; the controller never sees this one).
  Eigen::Matrix3d J_B{Eigen::Vector3d(50.0, 75.0, 100.0).asDiagonal()};
};

/// J ω̇ = −ω × (Jω + h_w) + T_c + T_d, q̇ = ½ q ⊗ ω, ḣ_w = −T_c, τw ḧ_w = −ḣ_w + sat(T_w).
/// All fixed-size; nothing here allocates.
class RigidBodyPlant {
 public:
  /// @param renormalize_quaternion  rescale q to unit norm after each step (default on).
  explicit RigidBodyPlant(const PlantParams& params, bool renormalize_quaternion = true);

  /// The time derivative of the state for constant inputs.
  PlantState Derivative(const PlantState& x, const PlantInputs& u) const;

  /// The same with J⁻¹ given (Step computes it once for its four stages).
  PlantState Derivative(const PlantState& x, const PlantInputs& u,
                        const Eigen::Matrix3d& J_inv_B) const;

  /// One classical RK4 step of dt_s [s] > 0 with the inputs held constant.
  PlantState Step(const PlantState& x, const PlantInputs& u, double dt_s) const;

  /// The torque the wheels apply to the body, T_c = −ḣ_w [N m], in B.
  static Eigen::Vector3d BodyControlTorque(const PlantState& x) { return -x.hdot_w_B(); }

  /// Total angular momentum expressed in I, R(q_IB)(Jω + h_w) [N m s]; conserved without T_d.
  static Eigen::Vector3d InertialMomentum(const PlantState& x, const Eigen::Matrix3d& J_B);

  const PlantParams& params() const { return params_; }

 private:
  PlantParams params_;
  bool renormalize_quaternion_;
};

}  // namespace adcs::plant
