#include "caputo_form.h"

#include <utility>

#include "adcs/common/demand.h"

namespace adcs::control {

CaputoForm::CaputoForm(std::unique_ptr<FractionalOperator> inner) : inner_{std::move(inner)} {
  ADCS_DEMAND(inner_ != nullptr);
}

Eigen::Vector3d CaputoForm::Step(const Eigen::Vector3d& f) noexcept {
  if (!have_f0_) {
    f0_ = f;
    have_f0_ = true;
  }
  return inner_->Step(f - f0_);
}

void CaputoForm::Reset() noexcept {
  inner_->Reset();
  f0_.setZero();
  have_f0_ = false;
}

}  // namespace adcs::control
