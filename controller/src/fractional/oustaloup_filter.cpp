#include "oustaloup_filter.h"

namespace adcs::control {

OustaloupFilter::OustaloupFilter(const double order, const double dt_s, const double low_radps,
                                 const double high_radps, const int n) {
  const OustaloupDesign design = DesignOustaloup(order, low_radps, high_radps, n);
  gain_ = design.gain;
  for (std::size_t k = 0; k < design.zeros_radps.size(); ++k) {
    sections_.push_back(
        TustinSection(design.zeros_radps[k], design.poles_radps[k], dt_s, /*prewarp=*/false));
  }
  state_.assign(sections_.size(), Eigen::Vector3d::Zero());
}

Eigen::Vector3d OustaloupFilter::Step(const Eigen::Vector3d& f) noexcept {
  Eigen::Vector3d x = gain_ * f;
  for (std::size_t k = 0; k < sections_.size(); ++k) {
    const FirstOrderSection& s = sections_[k];
    const Eigen::Vector3d y = s.b0 * x + state_[k];
    state_[k] = s.b1 * x - s.a1 * y;
    x = y;
  }
  return x;
}

void OustaloupFilter::Reset() noexcept {
  for (Eigen::Vector3d& s : state_) {
    s.setZero();
  }
}

}  // namespace adcs::control
