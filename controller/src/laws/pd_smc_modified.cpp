#include "adcs/control/laws/pd_smc_modified.h"

namespace adcs::control {

PdSmcModified::PdSmcModified(const PdSmcModifiedGains& gains, const LawSetup& setup)
    : gains_(gains), setup_(setup) {}

ControlOutput PdSmcModified::Update(const ControlInput& in) noexcept {
  const LawTerms t = ComputeLawTerms(in, setup_.reference, setup_.J_B, setup_.convention);
  ControlOutput out;
  out.q_e = t.q_e;
  out.w_e_radps = t.w_e;
  out.sliding_variable = 2.0 * gains_.kp * t.q_e + gains_.kd * t.w_e;  // eq. (12)
  const Eigen::Vector3d reaching =
      PowerRateTerm(out.sliding_variable, gains_.alpha, setup_.switching);
  out.body_torque_demand_nm = t.gyroscopic_nm -
                              (gains_.kp / gains_.kd) * setup_.J_B * t.Q_e * t.w_e -
                              (gains_.km / gains_.kd) * setup_.J_B * reaching;
  out.wheel_torque_cmd_nm = WheelCommandFor(out.body_torque_demand_nm, setup_.convention);
  return out;
}

}  // namespace adcs::control
