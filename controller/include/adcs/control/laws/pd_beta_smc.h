#pragma once
/// @file
/// PD^β-SMC, eqs. (20), (25): S = 2K_P q_e + K_D D^β ω_e,
/// T_control = ω × (Jω + h_w) − (K_P/K_D) J D^−β(Q_e ω_e) − K_f D^−β switch(S).
/// D^β and D^−β are streaming operators (controller/FRACTIONAL.md) sampled every control period.

#include "adcs/control/attitude_law.h"
#include "adcs/control/law_setup.h"
#include "adcs/control/laws/pd_beta_operators.h"

namespace adcs::control {

struct PdBetaSmcGains {
  double kp{6.8786};
  double kd{9.3969};
  double kf{2.3646};   ///< K_f, discontinuous gain [N m s^−β]
  double beta{0.2587}; ///< fractional order, 0 < β < 1
};

class PdBetaSmc final : public AttitudeLaw {
 public:
  /// Throws std::invalid_argument for a β outside (0, 1).
  PdBetaSmc(const PdBetaSmcGains& gains, const LawSetup& setup);
  ControlOutput Update(const ControlInput& in) noexcept override;
  void Reset() noexcept override;
  std::string_view name() const noexcept override { return "pd_beta_smc"; }

 private:
  PdBetaSmcGains gains_;
  LawSetup setup_;
  PdBetaOperators operators_;
};

}  // namespace adcs::control
