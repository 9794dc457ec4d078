#pragma once
/// @file
/// PD-SMC, eq. (19): S = 2K_P q_e + K_D ω_e,
/// T_control = ω × (Jω + h_w) − (K_P/K_D) J Q_e ω_e − K switch(S).

#include "adcs/control/attitude_law.h"
#include "adcs/control/law_setup.h"

namespace adcs::control {

struct PdSmcGains {
  double kp{2.3997};   ///< K_P, weight of the attitude error in S
  double kd{12.452};   ///< K_D, weight of the rate error in S [s]
  double k{0.72617};   ///< K, discontinuous gain [N m]
};

class PdSmc final : public AttitudeLaw {
 public:
  PdSmc(const PdSmcGains& gains, const LawSetup& setup);
  ControlOutput Update(const ControlInput& in) noexcept override;
  void Reset() noexcept override {}
  std::string_view name() const noexcept override { return "pd_smc"; }

 private:
  PdSmcGains gains_;
  LawSetup setup_;
};

}  // namespace adcs::control
