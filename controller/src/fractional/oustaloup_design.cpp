#include "adcs/control/fractional/oustaloup_design.h"

#include <cmath>

namespace adcs::control {

OustaloupDesign DesignOustaloup(const double order, const double low_radps, const double high_radps,
                                const int n) {
  OustaloupDesign design;
  const double ratio = high_radps / low_radps;
  const double pairs = 2.0 * n + 1.0;
  for (int k = -n; k <= n; ++k) {
    const double base = k + n + 0.5;
    design.zeros_radps.push_back(low_radps * std::pow(ratio, (base - 0.5 * order) / pairs));
    design.poles_radps.push_back(low_radps * std::pow(ratio, (base + 0.5 * order) / pairs));
  }
  design.gain = std::pow(high_radps, order);
  return design;
}

namespace {
// The corner frequency that Tustin maps to `w_radps` exactly.
double Prewarped(const double w_radps, const double dt_s) {
  return 2.0 / dt_s * std::tan(0.5 * w_radps * dt_s);
}
}  // namespace

FirstOrderSection TustinSection(double zero_radps, double pole_radps, const double dt_s,
                                const bool prewarp) {
  if (prewarp) {
    zero_radps = Prewarped(zero_radps, dt_s);
    pole_radps = Prewarped(pole_radps, dt_s);
  }
  // (s + z)/(s + p) with s = c (1 − q)/(1 + q), q = z^−1:
  //   = ((c + z) + (z − c) q) / ((c + p) + (p − c) q).
  const double c = 2.0 / dt_s;
  const double den = c + pole_radps;
  return FirstOrderSection{(c + zero_radps) / den, (zero_radps - c) / den, (pole_radps - c) / den};
}

}  // namespace adcs::control
