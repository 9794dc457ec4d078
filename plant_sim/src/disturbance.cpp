#include "adcs/plant/disturbance.h"

#include <cmath>

namespace adcs::plant {

UniformDisturbance::UniformDisturbance(const DisturbanceConfig& config)
    : config_(config), rng_(config.seed) {}

void UniformDisturbance::Draw() {
  for (int i = 0; i < 3; ++i) {
    const double unit = static_cast<double>(rng_() >> 11) * 0x1.0p-53;  // [0, 1)
    held_nm_(i) = (2.0 * unit - 1.0) * config_.bound_nm(i);
  }
}

Eigen::Vector3d UniformDisturbance::At(double t_s) {
  // A small tolerance keeps t = 60 s and t = 120 s inside the window despite accumulated
  // round-off in t = k·dt.
  constexpr double kTimeTol_s = 1e-9;
  if (!config_.enabled || t_s < config_.start_s - kTimeTol_s || t_s > config_.end_s + kTimeTol_s) {
    return Eigen::Vector3d::Zero();
  }
  const auto index = static_cast<std::int64_t>(
      std::floor((t_s - config_.start_s + kTimeTol_s) / config_.hold_period_s));
  while (held_index_ < index) {  // one draw per hold period, even if periods were skipped
    Draw();
    ++held_index_;
  }
  return held_nm_;
}

}  // namespace adcs::plant
