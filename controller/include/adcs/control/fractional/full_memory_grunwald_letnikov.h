#pragma once
/// @file
/// FullMemoryGrunwaldLetnikov: the reference D^order with the whole history (NOT real-time).
/// Its cost and memory grow with every sample (O(n) per step, it allocates); it exists for tests
/// and for the error table (controller/tools/fractional_error_table.cpp). Controllers use
/// MakeFractionalOperator instead.

#include <Eigen/Core>
#include <vector>

#include "adcs/control/fractional/fractional_operator.h"

namespace adcs::control {

class FullMemoryGrunwaldLetnikov {
 public:
  /// order: any finite non-zero value (a derivative if > 0, the RL integral if < 0); dt_s > 0 is
  /// the sample period [s]. form kCaputo subtracts the first sample from every input (for
  /// order < 0 both forms are the same RL integral, the form is ignored). Throws
  /// std::invalid_argument on a non-finite or zero order or a bad dt_s.
  FullMemoryGrunwaldLetnikov(double order, double dt_s,
                             FractionalForm form = FractionalForm::kRiemannLiouville);

  /// Feeds f(t_n), t_n = n dt (the first call is t = 0), and returns
  /// dt^−order Σ_{k=0}^{n} w_k f(t_{n−k}). Allocates.
  Eigen::Vector3d Step(const Eigen::Vector3d& f);

  /// Forgets the history: the next Step is t = 0 again.
  void Reset();

 private:
  double order_{};
  double scale_{};  // dt^−order
  bool caputo_{false};
  Eigen::Vector3d f0_{Eigen::Vector3d::Zero()};
  std::vector<double> weights_;
  std::vector<double> history_;  // f(t_k) − f0, 3 per sample
};

}  // namespace adcs::control
