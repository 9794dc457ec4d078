#pragma once
/// @file
/// The three streaming fractional operators both PD^β laws hold: D^β ω_e for the surface (20),
/// and D^−β of the kinematic term and of the reaching term (eqs. 25, 29).

#include <Eigen/Core>
#include <memory>

#include "adcs/control/fractional/fractional_operator.h"
#include "adcs/control/law_setup.h"

namespace adcs::control {

class PdBetaOperators {
 public:
  /// Throws std::invalid_argument for a β outside (0, 1) or a bad fractional configuration.
  PdBetaOperators(const LawSetup& setup, double beta)
      : d_beta_rate_(MakeFractionalOperator(setup.fractional, beta, setup.control_period_s)),
        i_beta_kinematic_(MakeFractionalOperator(setup.fractional, -beta, setup.control_period_s)),
        i_beta_reaching_(MakeFractionalOperator(setup.fractional, -beta, setup.control_period_s)) {}

  /// D^β ω_e [rad/s^(1+β)].
  Eigen::Vector3d RateDerivative(const Eigen::Vector3d& w_e) noexcept {
    return d_beta_rate_->Step(w_e);
  }
  /// D^−β (Q_e ω_e).
  Eigen::Vector3d KinematicIntegral(const Eigen::Vector3d& Q_e_w_e) noexcept {
    return i_beta_kinematic_->Step(Q_e_w_e);
  }
  /// D^−β of the reaching term (switch(S), or |S|^α switch(S)).
  Eigen::Vector3d ReachingIntegral(const Eigen::Vector3d& reaching) noexcept {
    return i_beta_reaching_->Step(reaching);
  }
  void Reset() noexcept {
    d_beta_rate_->Reset();
    i_beta_kinematic_->Reset();
    i_beta_reaching_->Reset();
  }

 private:
  std::unique_ptr<FractionalOperator> d_beta_rate_;
  std::unique_ptr<FractionalOperator> i_beta_kinematic_;
  std::unique_ptr<FractionalOperator> i_beta_reaching_;
};

}  // namespace adcs::control
