#include "adcs/control/fractional/full_memory_grunwald_letnikov.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "adcs/control/fractional/grunwald_letnikov_weights.h"

namespace adcs::control {

FullMemoryGrunwaldLetnikov::FullMemoryGrunwaldLetnikov(const double order, const double dt_s,
                                                       const FractionalForm form)
    : order_{order}, caputo_{form == FractionalForm::kCaputo && order > 0.0} {
  if (!std::isfinite(order) || order == 0.0) {
    throw std::invalid_argument(
        "FullMemoryGrunwaldLetnikov: order must be finite and non-zero, got " +
        std::to_string(order));
  }
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw std::invalid_argument("FullMemoryGrunwaldLetnikov: dt_s must be finite and > 0, got " +
                                std::to_string(dt_s));
  }
  scale_ = std::pow(dt_s, -order);
}

Eigen::Vector3d FullMemoryGrunwaldLetnikov::Step(const Eigen::Vector3d& f) {
  if (history_.empty()) {
    f0_ = caputo_ ? f : Eigen::Vector3d::Zero();
  }
  history_.push_back(f - f0_);
  const std::size_t n = history_.size() - 1;
  weights_.push_back(
      NextGrunwaldLetnikovWeight(weights_.empty() ? 1.0 : weights_.back(), order_, n));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k <= n; ++k) {
    sum += weights_[k] * history_[n - k];
  }
  return scale_ * sum;
}

void FullMemoryGrunwaldLetnikov::Reset() {
  history_.clear();
  weights_.clear();
  f0_.setZero();
}

}  // namespace adcs::control
