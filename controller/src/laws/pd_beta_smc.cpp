#include "adcs/control/laws/pd_beta_smc.h"

namespace adcs::control {

PdBetaSmc::PdBetaSmc(const PdBetaSmcGains& gains, const LawSetup& setup)
    : gains_(gains), setup_(setup), operators_(setup, gains.beta) {}

void PdBetaSmc::Reset() noexcept { operators_.Reset(); }

ControlOutput PdBetaSmc::Update(const ControlInput& in) noexcept {
  const LawTerms t = ComputeLawTerms(in, setup_.reference, setup_.J_B, setup_.convention);
  ControlOutput out;
  out.q_e = t.q_e;
  out.w_e_radps = t.w_e;
  // Eq. (20): S = 2K_P q_e + K_D D^β ω_e.
  out.sliding_variable = 2.0 * gains_.kp * t.q_e + gains_.kd * operators_.RateDerivative(t.w_e);
  const Eigen::Vector3d kinematic = operators_.KinematicIntegral(t.Q_e * t.w_e);
  const Eigen::Vector3d switching = operators_.ReachingIntegral(setup_.switching(out.sliding_variable));
  out.body_torque_demand_nm = t.gyroscopic_nm -
                              (gains_.kp / gains_.kd) * setup_.J_B * kinematic -
                              gains_.kf * switching;
  out.wheel_torque_cmd_nm = WheelCommandFor(out.body_torque_demand_nm, setup_.convention);
  return out;
}

}  // namespace adcs::control
