#pragma once
/// @file
/// Appendix B's random disturbance torque (eq. B.5), reproducible from a seed.

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace adcs::plant {

struct DisturbanceConfig {
  bool enabled{false};
  /// The window start ≤ t ≤ end [s] (paper: 60 s to 120 s).
  double start_s{60.0};
  double end_s{120.0};
  /// Per-axis bound b: T_d,i uniform on [−b_i, b_i], in B [N m] (paper: 5, 12, 7).
  Eigen::Vector3d bound_nm{5.0, 12.0, 7.0};
  /// How long each draw is held [s]. The paper does not say; default the plant step.
  double hold_period_s{0.001};
  std::uint64_t seed{1};
};

/// T_d(t): piecewise constant over hold periods counted from start_s, zero outside the window.
/// Draws come from a local mt19937_64 mapped to [−b, b] with 53-bit resolution, so a seed gives
/// the same torques on every machine. Query with non-decreasing t (one call per plant step).
class UniformDisturbance {
 public:
  explicit UniformDisturbance(const DisturbanceConfig& config);

  /// The disturbance torque in B [N m] over the step starting at t_s.
  Eigen::Vector3d At(double t_s);

  const DisturbanceConfig& config() const { return config_; }

 private:
  void Draw();

  DisturbanceConfig config_;
  std::mt19937_64 rng_;
  std::int64_t held_index_{-1};
  Eigen::Vector3d held_nm_{Eigen::Vector3d::Zero()};
};

}  // namespace adcs::plant
