#include "short_memory_grunwald_letnikov.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "adcs/control/fractional/grunwald_letnikov_weights.h"

namespace adcs::control {

ShortMemoryGrunwaldLetnikov::ShortMemoryGrunwaldLetnikov(const double order, const double dt_s,
                                                         const std::size_t memory_samples)
    : window_{memory_samples + 1} {
  const std::vector<double> weights = GrunwaldLetnikovWeights(order, window_);
  const double scale = std::pow(dt_s, -order);
  weights_reversed_.resize(window_);
  for (std::size_t k = 0; k < window_; ++k) {
    weights_reversed_[window_ - 1 - k] = scale * weights[k];
  }
  for (auto& axis : buffer_) {
    axis.assign(2 * window_, 0.0);
  }
  Reset();
}

Eigen::Vector3d ShortMemoryGrunwaldLetnikov::Step(const Eigen::Vector3d& f) noexcept {
  newest_ = (newest_ + 1 == window_) ? 0 : newest_ + 1;
  count_ = std::min(count_ + 1, window_);
  // The newest count_ samples are buffer[p + 1 + M − count_ … p + M], oldest first; they meet
  // the last count_ reversed weights (w_{count_−1} … w_0).
  const std::size_t first = newest_ + 1 + window_ - count_;
  const auto n = static_cast<Eigen::Index>(count_);
  const Eigen::Map<const Eigen::VectorXd> w(weights_reversed_.data() + (window_ - count_), n);
  Eigen::Vector3d out;
  for (Eigen::Index axis = 0; axis < 3; ++axis) {
    std::vector<double>& b = buffer_[static_cast<std::size_t>(axis)];
    b[newest_] = f[axis];
    b[newest_ + window_] = f[axis];
    out[axis] = w.dot(Eigen::Map<const Eigen::VectorXd>(b.data() + first, n));
  }
  return out;
}

void ShortMemoryGrunwaldLetnikov::Reset() noexcept {
  // The first Step advances to index 0.
  newest_ = window_ - 1;
  count_ = 0;
}

}  // namespace adcs::control
