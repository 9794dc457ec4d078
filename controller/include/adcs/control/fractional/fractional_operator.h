#pragma once
/// @file
/// Streaming fractional-order operators D^order on a 3-vector signal sampled every dt, with a
/// bounded cost per sample: order > 0 is a derivative (0 < order < 1), order < 0 the
/// Riemann–Liouville integral D^−β (0 < β < 1). See controller/FRACTIONAL.md.

#include <Eigen/Core>
#include <cstddef>
#include <memory>

namespace adcs::control {

/// How D^order is approximated.
enum class FractionalMethod {
  kGrunwaldLetnikov,  ///< short-memory Grünwald–Letnikov sum over a fixed window
  kOustaloup,         ///< Oustaloup's recursive approximation, discretised (Tustin)
};

/// Which definition of the derivative: they differ by the initial-value term.
enum class FractionalForm {
  kRiemannLiouville,  ///< plain Grünwald–Letnikov / RL: no initial-value term
  kCaputo,            ///< eq. (21): D^β applied to f − f(0)
};

struct FractionalConfig {
  FractionalMethod method{FractionalMethod::kGrunwaldLetnikov};
  FractionalForm form{FractionalForm::kRiemannLiouville};
  /// Grünwald–Letnikov window length [s] (rounded to whole samples, at least 1).
  double memory_s{10.0};
  /// Oustaloup fitting band [rad/s] and order N (2N+1 pole–zero pairs).
  double oustaloup_low_radps{1e-3};
  double oustaloup_high_radps{1e3};
  int oustaloup_order{5};
};

/// Streams one sample at a time; Step never allocates.
class FractionalOperator {
 public:
  virtual ~FractionalOperator() = default;
  /// Feeds f(t_k) and returns (D^order f)(t_k). The first call is t = 0.
  virtual Eigen::Vector3d Step(const Eigen::Vector3d& f) noexcept = 0;
  /// Back to t = 0, no memory.
  virtual void Reset() noexcept = 0;
};

/// Builds an operator of the given order (non-zero, |order| < 1) for sample period dt_s > 0.
/// Throws std::invalid_argument naming the bad parameter.
std::unique_ptr<FractionalOperator> MakeFractionalOperator(const FractionalConfig& config,
                                                           double order, double dt_s);

}  // namespace adcs::control
