#include "adcs/control/laws/pd_smc.h"

namespace adcs::control {

PdSmc::PdSmc(const PdSmcGains& gains, const LawSetup& setup) : gains_(gains), setup_(setup) {}

ControlOutput PdSmc::Update(const ControlInput& in) noexcept {
  const LawTerms t = ComputeLawTerms(in, setup_.reference, setup_.J_B, setup_.convention);
  ControlOutput out;
  out.q_e = t.q_e;
  out.w_e_radps = t.w_e;
  out.sliding_variable = 2.0 * gains_.kp * t.q_e + gains_.kd * t.w_e;  // eq. (12)
  out.body_torque_demand_nm = t.gyroscopic_nm -
                              (gains_.kp / gains_.kd) * setup_.J_B * t.Q_e * t.w_e -
                              gains_.k * setup_.switching(out.sliding_variable);
  out.wheel_torque_cmd_nm = WheelCommandFor(out.body_torque_demand_nm, setup_.convention);
  return out;
}

}  // namespace adcs::control
