#include "adcs/control/laws/pd_beta_smc_modified.h"

namespace adcs::control {

PdBetaSmcModified::PdBetaSmcModified(const PdBetaSmcModifiedGains& gains, const LawSetup& setup)
    : gains_(gains),
      setup_(setup),
      d_beta_rate_(MakeFractionalOperator(setup.fractional, gains.beta, setup.control_period_s)),
      i_beta_kinematic_(
          MakeFractionalOperator(setup.fractional, -gains.beta, setup.control_period_s)),
      i_beta_reaching_(
          MakeFractionalOperator(setup.fractional, -gains.beta, setup.control_period_s)) {}

void PdBetaSmcModified::Reset() noexcept {
  d_beta_rate_->Reset();
  i_beta_kinematic_->Reset();
  i_beta_reaching_->Reset();
}

ControlOutput PdBetaSmcModified::Update(const ControlInput& in) noexcept {
  const LawTerms t = ComputeLawTerms(in, setup_.reference, setup_.J_B, setup_.convention);
  ControlOutput out;
  out.q_e = t.q_e;
  out.w_e_radps = t.w_e;
  out.sliding_variable = 2.0 * gains_.kp * t.q_e + gains_.kd * d_beta_rate_->Step(t.w_e);  // (20)
  const Eigen::Vector3d kinematic = i_beta_kinematic_->Step(t.Q_e * t.w_e);
  const Eigen::Vector3d reaching = i_beta_reaching_->Step(
      PowerRateTerm(out.sliding_variable, gains_.alpha, setup_.switching));
  out.body_torque_demand_nm = t.gyroscopic_nm -
                              (gains_.kp / gains_.kd) * setup_.J_B * kinematic -
                              (gains_.kmf / gains_.kd) * setup_.J_B * reaching;
  out.wheel_torque_cmd_nm = WheelCommandFor(out.body_torque_demand_nm, setup_.convention);
  return out;
}

}  // namespace adcs::control
