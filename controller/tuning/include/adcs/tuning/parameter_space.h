#pragma once
/// @file
/// The search space of one law: which gains are tuned, in which order, and Table 2's band for
/// each. Maps a search vector x to the law's gains and back, and reports the gains in the
/// normalised form under which eq. (30) is invariant (controller/README.md, "Tuning").

#include <optional>
#include <string>
#include <vector>

#include "adcs/control/controller_config.h"

namespace adcs::tuning {

/// One tuned parameter: its LawGains field name ("kp", "kd", "k", "beta", "alpha"), that
/// field, and its band (all from the law registry, adcs/control/law_registry.h).
struct ParameterBand {
  std::string name;
  double control::LawGains::*member{nullptr};
  double lower{0.0};
  double upper{0.0};
};

/// The ordered parameters of a law (paper Section 3.3): PD-SMC [K_P, K_D, K]; PD^β-SMC
/// [K_P, K_D, K_f, β]; PD-SMC modified [K_P, K_D, K_m, α]; PD^β-SMC modified
/// [K_P, K_D, K_mf, β, α]. With `fixed_kd` set, K_D is not searched but held at that value.
class ParameterSpace {
 public:
  /// Table 2's bands, with three choices the paper does not make (controller/README.md, "Tuning"):
  /// K_D's lower bound 0.1 instead of 0 (the laws divide by K_D), β's upper bound 0.99
  /// instead of 1 (the operators need 0 < β < 1), α in [0.05, 0.95].
  /// Throws std::invalid_argument if fixed_kd is not positive.
  static ParameterSpace TableTwo(control::LawKind law, std::optional<double> fixed_kd = {});

  control::LawKind law() const { return law_; }
  const std::vector<ParameterBand>& bands() const { return bands_; }
  std::size_t size() const { return bands_.size(); }
  std::vector<double> lower() const;
  std::vector<double> upper() const;
  std::optional<double> fixed_kd() const { return fixed_kd_; }

  /// `base` with the searched gains replaced by x (size() entries, in band order). Throws
  /// std::invalid_argument on a wrong size.
  control::LawGains ToGains(const std::vector<double>& x, const control::LawGains& base) const;
  /// The search vector of a gain set (the inverse of ToGains).
  std::vector<double> FromGains(const control::LawGains& gains) const;
  /// True if every entry of x lies in its band.
  bool Contains(const std::vector<double>& x) const;

 private:
  control::LawKind law_{control::LawKind::kPdSmc};
  std::vector<ParameterBand> bands_;
  std::optional<double> fixed_kd_;
};

/// The gains under which eq. (30) is invariant with sgn switching: the sliding surface
/// direction λ = K_P/K_D [1/s-free ratio] and the effective reaching gain, K (or K_f) for the
/// constant-rate laws and K_m·K_D^(α−1) (or K_mf·K_D^(α−1)) for the power-rate laws. Scaling
/// K_P and K_D together (with K_m·K_D^(α−1) held) leaves sgn-switched laws unchanged;
/// saturation's boundary layer breaks that invariance.
struct NormalisedGains {
  double kp_over_kd{0.0};
  double effective_reaching_gain{0.0};
};

NormalisedGains Normalise(control::LawKind law, const control::LawGains& gains);

}  // namespace adcs::tuning
