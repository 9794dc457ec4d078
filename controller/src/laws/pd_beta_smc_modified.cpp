#include "adcs/control/laws/pd_beta_smc_modified.h"

namespace adcs::control {

PdBetaSmcModified::PdBetaSmcModified(const PdBetaSmcModifiedGains& gains, const LawSetup& setup)
    : gains_(gains), setup_(setup), operators_(setup, gains.beta) {}

void PdBetaSmcModified::Reset() noexcept { operators_.Reset(); }

ControlOutput PdBetaSmcModified::Update(const ControlInput& in) noexcept {
  const LawTerms t = ComputeLawTerms(in, setup_.reference, setup_.J_B, setup_.convention);
  ControlOutput out;
  out.q_e = t.q_e;
  out.w_e_radps = t.w_e;
  // Eq. (20): S = 2K_P q_e + K_D D^β ω_e.
  out.sliding_variable = 2.0 * gains_.kp * t.q_e + gains_.kd * operators_.RateDerivative(t.w_e);
  const Eigen::Vector3d kinematic = operators_.KinematicIntegral(t.Q_e * t.w_e);
  const Eigen::Vector3d reaching = operators_.ReachingIntegral(
      PowerRateTerm(out.sliding_variable, gains_.alpha, setup_.switching));
  out.body_torque_demand_nm = t.gyroscopic_nm -
                              (gains_.kp / gains_.kd) * setup_.J_B * kinematic -
                              (gains_.kmf / gains_.kd) * setup_.J_B * reaching;
  out.wheel_torque_cmd_nm = WheelCommandFor(out.body_torque_demand_nm, setup_.convention);
  return out;
}

}  // namespace adcs::control
