#pragma once
// OustaloupFilter: the discretised Oustaloup approximation streamed as a cascade of 2N + 1
// first-order IIR sections (transposed direct form II, one state per section and axis).
// Internal to the library; built (and validated) by MakeFractionalOperator.

#include <Eigen/Core>
#include <vector>

#include "adcs/control/fractional/fractional_operator.h"
#include "adcs/control/fractional/oustaloup_design.h"

namespace adcs::control {

class OustaloupFilter final : public FractionalOperator {
 public:
  OustaloupFilter(double order, double dt_s, double low_radps, double high_radps, int n);

  /// 2N + 1 sections: 3 multiply-adds per section and axis, plus one gain multiply.
  Eigen::Vector3d Step(const Eigen::Vector3d& f) noexcept override;
  /// Zero state: the filter starts at rest, as the RL operator at t = 0.
  void Reset() noexcept override;

 private:
  double gain_{1.0};
  std::vector<FirstOrderSection> sections_;
  std::vector<Eigen::Vector3d> state_;  // one per section
};

}  // namespace adcs::control
