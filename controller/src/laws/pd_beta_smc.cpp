#include "adcs/control/laws/pd_beta_smc.h"

namespace adcs::control {

PdBetaSmc::PdBetaSmc(const PdBetaSmcGains& gains, const LawSetup& setup)
    : gains_(gains),
      setup_(setup),
      d_beta_rate_(MakeFractionalOperator(setup.fractional, gains.beta, setup.control_period_s)),
      i_beta_kinematic_(
          MakeFractionalOperator(setup.fractional, -gains.beta, setup.control_period_s)),
      i_beta_switch_(MakeFractionalOperator(setup.fractional, -gains.beta, setup.control_period_s)) {}

void PdBetaSmc::Reset() noexcept {
  d_beta_rate_->Reset();
  i_beta_kinematic_->Reset();
  i_beta_switch_->Reset();
}

ControlOutput PdBetaSmc::Update(const ControlInput& in) noexcept {
  const LawTerms t = ComputeLawTerms(in, setup_.reference, setup_.J_B, setup_.convention);
  ControlOutput out;
  out.q_e = t.q_e;
  out.w_e_radps = t.w_e;
  out.sliding_variable = 2.0 * gains_.kp * t.q_e + gains_.kd * d_beta_rate_->Step(t.w_e);  // (20)
  const Eigen::Vector3d kinematic = i_beta_kinematic_->Step(t.Q_e * t.w_e);
  const Eigen::Vector3d switching = i_beta_switch_->Step(setup_.switching(out.sliding_variable));
  out.body_torque_demand_nm = t.gyroscopic_nm -
                              (gains_.kp / gains_.kd) * setup_.J_B * kinematic -
                              gains_.kf * switching;
  out.wheel_torque_cmd_nm = WheelCommandFor(out.body_torque_demand_nm, setup_.convention);
  return out;
}

}  // namespace adcs::control
