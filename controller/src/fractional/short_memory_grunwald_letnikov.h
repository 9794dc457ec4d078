#pragma once
// ShortMemoryGrunwaldLetnikov: D^order f(t_n) ≈ dt^−order Σ_{k=0}^{min(n, L)} w_k f(t_{n−k}).
// Internal to the library; built (and validated) by MakeFractionalOperator.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "adcs/control/fractional/fractional_operator.h"

namespace adcs::control {

class ShortMemoryGrunwaldLetnikov final : public FractionalOperator {
 public:
  /// memory_samples = L ≥ 1: the window holds the newest L + 1 samples f(t_n) … f(t_{n−L}).
  ShortMemoryGrunwaldLetnikov(double order, double dt_s, std::size_t memory_samples);

  Eigen::Vector3d Step(const Eigen::Vector3d& f) noexcept override;
  void Reset() noexcept override;

 private:
  // Window of M = L + 1 samples per axis, stored twice (positions p and p + M) so that the
  // newest M samples are always one contiguous run, oldest first: buffer[p + 1 … p + M].
  // The weights are stored reversed and pre-scaled by dt^−order, so that each axis is one
  // contiguous dot product of length min(n + 1, M): L + 1 multiply-adds per axis per step.
  std::size_t window_{};                       // M = L + 1
  std::vector<double> weights_reversed_;       // [j] = dt^−order w_{M−1−j}
  std::array<std::vector<double>, 3> buffer_;  // 2 M per axis
  std::size_t newest_{};                       // p: index of the newest sample in [0, M)
  std::size_t count_{};                        // samples seen, saturates at M
};

}  // namespace adcs::control
