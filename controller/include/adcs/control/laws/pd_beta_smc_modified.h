#pragma once
/// @file
/// PD^β-SMC with the power-rate reaching law, eqs. (28)–(29): S = 2K_P q_e + K_D D^β ω_e,
/// T_control = ω × (Jω + h_w) − (K_P/K_D) J D^−β(Q_e ω_e) − (K_mf/K_D) J D^−β(|S|^α switch(S)).

#include "adcs/control/attitude_law.h"
#include "adcs/control/law_setup.h"
#include "adcs/control/laws/pd_beta_operators.h"

namespace adcs::control {

struct PdBetaSmcModifiedGains {
  double kp{3.6797};
  double kd{34.0124};
  double kmf{0.7};      ///< K_mf of the reaching law
  double beta{0.1065};  ///< fractional order, 0 < β < 1
  double alpha{0.5};    ///< power-rate exponent, 0 < α < 1 (not given by the paper)
};

class PdBetaSmcModified final : public AttitudeLaw {
 public:
  /// Throws std::invalid_argument for a β outside (0, 1).
  PdBetaSmcModified(const PdBetaSmcModifiedGains& gains, const LawSetup& setup);
  ControlOutput Update(const ControlInput& in) noexcept override;
  void Reset() noexcept override;
  std::string_view name() const noexcept override { return "pd_beta_smc_modified"; }

 private:
  PdBetaSmcModifiedGains gains_;
  LawSetup setup_;
  PdBetaOperators operators_;
};

}  // namespace adcs::control
