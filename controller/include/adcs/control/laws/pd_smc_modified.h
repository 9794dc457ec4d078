#pragma once
/// @file
/// PD-SMC with the power-rate ("modified") reaching law, eqs. (26)–(27): Ṡ = −K_m |S|^α sgn(S),
/// T_control = ω × (Jω + h_w) − (K_P/K_D) J Q_e ω_e − (K_m/K_D) J |S|^α switch(S).

#include "adcs/control/attitude_law.h"
#include "adcs/control/law_setup.h"

namespace adcs::control {

struct PdSmcModifiedGains {
  double kp{2.53382};
  double kd{10.3046};
  double km{0.21542};  ///< K_m of the reaching law [(units of S)^(1−α)/s]
  double alpha{0.5};   ///< power-rate exponent, 0 < α < 1 (not given by the paper)
};

class PdSmcModified final : public AttitudeLaw {
 public:
  PdSmcModified(const PdSmcModifiedGains& gains, const LawSetup& setup);
  ControlOutput Update(const ControlInput& in) noexcept override;
  void Reset() noexcept override {}
  std::string_view name() const noexcept override { return "pd_smc_modified"; }

 private:
  PdSmcModifiedGains gains_;
  LawSetup setup_;
};

}  // namespace adcs::control
