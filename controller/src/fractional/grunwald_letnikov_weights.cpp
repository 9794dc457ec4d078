#include "adcs/control/fractional/grunwald_letnikov_weights.h"

namespace adcs::control {

double NextGrunwaldLetnikovWeight(const double w_previous, const double order,
                                  const std::size_t k) noexcept {
  if (k == 0) {
    return 1.0;
  }
  return w_previous * (1.0 - (order + 1.0) / static_cast<double>(k));
}

std::vector<double> GrunwaldLetnikovWeights(const double order, const std::size_t count) {
  std::vector<double> weights;
  weights.reserve(count);
  double w = 1.0;
  for (std::size_t k = 0; k < count; ++k) {
    w = NextGrunwaldLetnikovWeight(w, order, k);
    weights.push_back(w);
  }
  return weights;
}

}  // namespace adcs::control
