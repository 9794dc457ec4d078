#include "adcs/tuning/parameter_space.h"

#include <cmath>
#include <stdexcept>

#include "adcs/control/law_registry.h"

namespace adcs::tuning {

ParameterSpace ParameterSpace::TableTwo(control::LawKind law, std::optional<double> fixed_kd) {
  if (fixed_kd && !(*fixed_kd > 0.0)) {
    throw std::invalid_argument("fixed K_D must be positive, got " + std::to_string(*fixed_kd));
  }
  ParameterSpace s;
  s.law_ = law;
  s.fixed_kd_ = fixed_kd;
  // Table 2's bands, from the law registry.
  for (const control::GainSpec& g : control::Info(law).gains) {
    if (fixed_kd && g.member == &control::LawGains::kd) continue;
    s.bands_.push_back({g.field, g.member, g.lower, g.upper});
  }
  return s;
}

std::vector<double> ParameterSpace::lower() const {
  std::vector<double> v;
  for (const auto& b : bands_) v.push_back(b.lower);
  return v;
}

std::vector<double> ParameterSpace::upper() const {
  std::vector<double> v;
  for (const auto& b : bands_) v.push_back(b.upper);
  return v;
}

control::LawGains ParameterSpace::ToGains(const std::vector<double>& x,
                                          const control::LawGains& base) const {
  if (x.size() != bands_.size()) {
    throw std::invalid_argument("search vector has " + std::to_string(x.size()) +
                                " entries, the space has " + std::to_string(bands_.size()));
  }
  control::LawGains g = base;
  if (fixed_kd_) g.kd = *fixed_kd_;
  for (std::size_t i = 0; i < x.size(); ++i) g.*bands_[i].member = x[i];
  return g;
}

std::vector<double> ParameterSpace::FromGains(const control::LawGains& g) const {
  std::vector<double> x;
  for (const auto& b : bands_) x.push_back(g.*b.member);
  return x;
}

bool ParameterSpace::Contains(const std::vector<double>& x) const {
  if (x.size() != bands_.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= bands_[i].lower && x[i] <= bands_[i].upper)) return false;
  }
  return true;
}

NormalisedGains Normalise(control::LawKind law, const control::LawGains& g) {
  NormalisedGains n;
  n.kp_over_kd = g.kp / g.kd;
  n.effective_reaching_gain =
      control::IsPowerRate(law) ? g.k * std::pow(g.kd, g.alpha - 1.0) : g.k;
  return n;
}

}  // namespace adcs::tuning
