#include "adcs/control/fractional/full_memory_grunwald_letnikov.h"

#include <array>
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
  const Eigen::Vector3d g = f - f0_;
  history_.insert(history_.end(), {g[0], g[1], g[2]});
  const std::size_t n = history_.size() / 3 - 1;
  weights_.push_back(
      NextGrunwaldLetnikovWeight(weights_.empty() ? 1.0 : weights_.back(), order_, n));
  // Plain loops over doubles (fast in debug builds too): Σ_k w_k g(t_{n−k}).
  std::array<double, 3> sum{0.0, 0.0, 0.0};
  for (std::size_t k = 0; k <= n; ++k) {
    const double* sample = &history_[3 * (n - k)];
    for (std::size_t axis = 0; axis < 3; ++axis) {
      sum[axis] += weights_[k] * sample[axis];
    }
  }
  return scale_ * Eigen::Vector3d{sum[0], sum[1], sum[2]};
}

void FullMemoryGrunwaldLetnikov::Reset() {
  history_.clear();
  weights_.clear();
  f0_.setZero();
}

}  // namespace adcs::control
