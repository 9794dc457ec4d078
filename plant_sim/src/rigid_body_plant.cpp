#include "adcs/plant/rigid_body_plant.h"

#include "adcs/common/demand.h"
#include "adcs/common/wheel_model.h"

namespace adcs::plant {

RigidBodyPlant::RigidBodyPlant(const PlantParams& params, bool renormalize_quaternion)
    : params_(params), renormalize_quaternion_(renormalize_quaternion) {}

PlantState RigidBodyPlant::Derivative(const PlantState& x, const PlantInputs& u) const {
  return Derivative(x, u, u.J_B.inverse());
}

PlantState RigidBodyPlant::Derivative(const PlantState& x, const PlantInputs& u,
                                      const Eigen::Matrix3d& J_inv_B) const {
  const Eigen::Vector3d w = x.w_IB_B();
  const Eigen::Vector3d h_w = x.h_w_B();
  const Eigen::Vector3d T_c = BodyControlTorque(x);
  PlantState dx;
  // Eq. (3): J ω̇ = −ω × (Jω + h_w) + T_c + T_d.
  dx.w_IB_B() = J_inv_B * (-w.cross(u.J_B * w + h_w) + T_c + u.disturbance_torque_nm);
  dx.q_IB() = QuaternionRate(x.q_IB(), w);  // eq. (4)
  dx.h_w_B() = x.hdot_w_B();                 // eq. (7)
  for (int i = 0; i < 3; ++i) {               // eq. (5), limit before the lag
    const double limited = LimitWheelTorque(u.wheel_torque_cmd_nm(i), params_.wheel_torque_limit_nm);
    dx.hdot_w_B()(i) = WheelTorqueRate(x.hdot_w_B()(i), limited, params_.wheel_time_constant_s);
  }
  return dx;
}

PlantState RigidBodyPlant::Step(const PlantState& x, const PlantInputs& u, double dt_s) const {
  ADCS_DEMAND(dt_s > 0.0);
  using V = PlantState::Vector;
  const V& x0 = x.vector();
  const Eigen::Matrix3d J_inv = u.J_B.inverse();  // once per step, not per stage
  const V k1 = Derivative(x, u, J_inv).vector();
  const V k2 = Derivative(PlantState(V(x0 + 0.5 * dt_s * k1)), u, J_inv).vector();
  const V k3 = Derivative(PlantState(V(x0 + 0.5 * dt_s * k2)), u, J_inv).vector();
  const V k4 = Derivative(PlantState(V(x0 + dt_s * k3)), u, J_inv).vector();
  PlantState next(V(x0 + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)));
  if (renormalize_quaternion_) next.q_IB().normalize();
  return next;
}

Eigen::Vector3d RigidBodyPlant::InertialMomentum(const PlantState& x, const Eigen::Matrix3d& J_B) {
  const Eigen::Matrix3d R_IB = ToEigen(x.q_IB()).normalized().toRotationMatrix();
  return R_IB * (J_B * x.w_IB_B() + x.h_w_B());
}

}  // namespace adcs::plant
