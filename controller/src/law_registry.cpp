#include "adcs/control/law_registry.h"

#include <stdexcept>

#include "adcs/control/laws/pd_beta_smc.h"
#include "adcs/control/laws/pd_beta_smc_modified.h"
#include "adcs/control/laws/pd_smc.h"
#include "adcs/control/laws/pd_smc_modified.h"

namespace adcs::control {
namespace {

using R = GainSpec::Range;

// Table 2's bands (tuning/parameter_space.h gives the three choices the paper does not make:
// K_D >= 0.1, β <= 0.99, α in [0.05, 0.95]). Units follow from the laws' headers with S free of
// units: S = 2K_P q_e + K_D D^β ω_e makes K_D [s^(1+β)] ([s] for β = 0); the reaching gain is
// K [N m] in "− K switch(S)", K_m [1/s] in "− (K_m/K_D) J |S|^α switch(S)", K_f [N m s^−β] in
// "− K_f D^−β switch(S)" and K_mf [1/s] in "− (K_mf/K_D) J D^−β(|S|^α switch(S))".
constexpr GainSpec kKp{"kp", "kp", &LawGains::kp, "1", 0.0, 10.0, R::kNonNegative};
constexpr GainSpec kKd{"kd", "kd", &LawGains::kd, "s", 0.1, 20.0, R::kPositive};
constexpr GainSpec kKdFractional{"kd", "kd", &LawGains::kd, "s^(1+β)", 0.1, 20.0, R::kPositive};
// PD^β-SMC modified: K_D from 1 (controller/README.md, "Tuning").
constexpr GainSpec kKdFractionalModified{"kd", "kd", &LawGains::kd, "s^(1+β)", 1.0, 20.0,
                                         R::kPositive};
constexpr GainSpec kBeta{"beta", "beta", &LawGains::beta, "1", 0.5, 0.99, R::kOpenUnit};
constexpr GainSpec kAlpha{"alpha", "alpha", &LawGains::alpha, "1", 0.05, 0.95, R::kOpenUnit};

constexpr GainSpec kPdSmcGains[] = {
    kKp, kKd, {"k", "k", &LawGains::k, "N m", 0.0, 2.5, R::kNonNegative}};
constexpr GainSpec kPdSmcModifiedGains[] = {
    kKp, kKd, {"km", "k", &LawGains::k, "1/s", 0.0, 2.5, R::kNonNegative}, kAlpha};
constexpr GainSpec kPdBetaSmcGains[] = {
    kKp, kKdFractional, {"kf", "k", &LawGains::k, "N m s^−β", 0.5, 2.5, R::kNonNegative}, kBeta};
constexpr GainSpec kPdBetaSmcModifiedGains[] = {
    kKp, kKdFractionalModified, {"kmf", "k", &LawGains::k, "1/s", 0.5, 2.5, R::kNonNegative},
    kBeta, kAlpha};

std::unique_ptr<AttitudeLaw> MakePdSmc(const LawGains& g, const LawSetup& s) {
  return std::make_unique<PdSmc>(PdSmcGains{g.kp, g.kd, g.k}, s);
}
std::unique_ptr<AttitudeLaw> MakePdSmcModified(const LawGains& g, const LawSetup& s) {
  return std::make_unique<PdSmcModified>(PdSmcModifiedGains{g.kp, g.kd, g.k, g.alpha}, s);
}
std::unique_ptr<AttitudeLaw> MakePdBetaSmc(const LawGains& g, const LawSetup& s) {
  return std::make_unique<PdBetaSmc>(PdBetaSmcGains{g.kp, g.kd, g.k, g.beta}, s);
}
std::unique_ptr<AttitudeLaw> MakePdBetaSmcModified(const LawGains& g, const LawSetup& s) {
  return std::make_unique<PdBetaSmcModified>(
      PdBetaSmcModifiedGains{g.kp, g.kd, g.k, g.beta, g.alpha}, s);
}

// In LawKind order.
const LawInfo kLaws[] = {
    {LawKind::kPdSmc, "pd_smc", "PD-SMC", false, false, kPdSmcGains, MakePdSmc},
    {LawKind::kPdSmcModified, "pd_smc_modified", "PD-SMC modified", false, true,
     kPdSmcModifiedGains, MakePdSmcModified},
    {LawKind::kPdBetaSmc, "pd_beta_smc", "PD^β-SMC", true, false, kPdBetaSmcGains,
     MakePdBetaSmc},
    {LawKind::kPdBetaSmcModified, "pd_beta_smc_modified", "PD^β-SMC modified", true, true,
     kPdBetaSmcModifiedGains, MakePdBetaSmcModified},
};

}  // namespace

std::span<const LawInfo> Laws() { return kLaws; }

const LawInfo& Info(LawKind law) {
  for (const LawInfo& info : kLaws) {
    if (info.kind == law) return info;
  }
  throw std::invalid_argument("law " + std::to_string(static_cast<int>(law)) +
                              " is not in the registry");
}

const LawInfo* FindLaw(std::string_view name) {
  for (const LawInfo& info : kLaws) {
    if (name == info.name) return &info;
  }
  return nullptr;
}

}  // namespace adcs::control
