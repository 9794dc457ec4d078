#pragma once
// CaputoForm: the Caputo derivative as the inner (Riemann–Liouville) operator applied to
// f − f(0), f(0) being the first sample after construction or Reset (eq. 21 for 0 < β < 1:
// D^β_C f = D^β_RL (f − f(0))). Only for derivatives: for order < 0 Caputo and RL are the same
// integral and MakeFractionalOperator does not wrap.

#include <Eigen/Core>
#include <memory>

#include "adcs/control/fractional/fractional_operator.h"

namespace adcs::control {

class CaputoForm final : public FractionalOperator {
 public:
  explicit CaputoForm(std::unique_ptr<FractionalOperator> inner);

  Eigen::Vector3d Step(const Eigen::Vector3d& f) noexcept override;
  void Reset() noexcept override;

 private:
  std::unique_ptr<FractionalOperator> inner_;
  Eigen::Vector3d f0_{Eigen::Vector3d::Zero()};
  bool have_f0_{false};
};

}  // namespace adcs::control
