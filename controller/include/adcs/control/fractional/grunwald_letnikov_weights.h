#pragma once
/// @file
/// The Grünwald–Letnikov weights w_k = (−1)^k binom(order, k), the one place they are computed.
/// Both the real-time short-memory operator and the full-memory reference use them.

#include <cstddef>
#include <vector>

namespace adcs::control {

/// Weight k ≥ 1 from weight k − 1: w_k = w_{k−1} (1 − (order + 1) / k), with w_0 = 1.
/// Any finite order is accepted; k = 0 is a caller error and returns 1 (w_0).
double NextGrunwaldLetnikovWeight(double w_previous, double order, std::size_t k) noexcept;

/// The first `count` weights w_0 … w_{count−1} of D^order (unscaled: no dt^−order factor).
/// Allocates; for set-up only.
std::vector<double> GrunwaldLetnikovWeights(double order, std::size_t count);

}  // namespace adcs::control
