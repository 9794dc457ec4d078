#pragma once
/// @file
/// Oustaloup's recursive approximation of s^order (as FOMCON's oustapp) and the Tustin map of
/// its first-order sections. Set-up code: allocates, not for the loop.

#include <vector>

namespace adcs::control {

/// G(s) = gain Π_{k=−N}^{N} (s + zeros_radps[k]) / (s + poles_radps[k]): 2N + 1 real zero/pole
/// pairs in the band [wb, wh] [rad/s], with
///   zero_k = wb (wh/wb)^((k + N + (1 − order)/2) / (2N + 1)),
///   pole_k = wb (wh/wb)^((k + N + (1 + order)/2) / (2N + 1)),  gain = wh^order.
/// Inside the band |G(jω)| ≈ ω^order and arg G(jω) ≈ order π/2; works for −1 < order < 1
/// (negative orders approximate the integral). Outside the band G flattens: G(0) ≈ wb^order,
/// G(∞) = wh^order.
struct OustaloupDesign {
  std::vector<double> zeros_radps;
  std::vector<double> poles_radps;
  double gain{1.0};
};

/// Preconditions (checked by MakeFractionalOperator, not here): 0 < low < high, N ≥ 1.
OustaloupDesign DesignOustaloup(double order, double low_radps, double high_radps, int n);

/// One discrete first-order section y_n = b0 x_n + b1 x_{n−1} − a1 y_{n−1}.
struct FirstOrderSection {
  double b0{1.0};
  double b1{0.0};
  double a1{0.0};
};

/// Tustin map of (s + zero) / (s + pole), s = c (1 − z^−1)/(1 + z^−1), with c = 2/dt, or with
/// prewarp each corner ω is first replaced by (2/dt) tan(ω dt/2) so it lands at ω exactly
/// (precondition: ω < π/dt). Always stable for pole > 0; the DC gain zero/pole is kept without
/// prewarp.
FirstOrderSection TustinSection(double zero_radps, double pole_radps, double dt_s, bool prewarp);

}  // namespace adcs::control
