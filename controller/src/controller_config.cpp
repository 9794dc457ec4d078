#include "adcs/control/controller_config.h"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "adcs/config/yaml_reader.h"
#include "adcs/control/law_setup.h"
#include "adcs/control/laws/pd_beta_smc.h"
#include "adcs/control/laws/pd_beta_smc_modified.h"
#include "adcs/control/laws/pd_smc.h"
#include "adcs/control/laws/pd_smc_modified.h"

namespace adcs::control {
namespace {

using config::YamlReader;

LawKind ParseLaw(const std::string& name) {
  if (name == "pd_smc") return LawKind::kPdSmc;
  if (name == "pd_smc_modified") return LawKind::kPdSmcModified;
  if (name == "pd_beta_smc") return LawKind::kPdBetaSmc;
  return LawKind::kPdBetaSmcModified;
}

std::string_view ReachingGainKey(LawKind law) {
  switch (law) {
    case LawKind::kPdSmc: return "k";
    case LawKind::kPdSmcModified: return "km";
    case LawKind::kPdBetaSmc: return "kf";
    case LawKind::kPdBetaSmcModified: return "kmf";
  }
  return "k";
}

LawGains ReadGains(const YamlReader& r, LawKind law) {
  const std::string_view k_key = ReachingGainKey(law);
  if (IsFractional(law) && IsPowerRate(law)) {
    r.RejectUnknownKeys({"kp", "kd", k_key, "beta", "alpha"});
  } else if (IsFractional(law)) {
    r.RejectUnknownKeys({"kp", "kd", k_key, "beta"});
  } else if (IsPowerRate(law)) {
    r.RejectUnknownKeys({"kp", "kd", k_key, "alpha"});
  } else {
    r.RejectUnknownKeys({"kp", "kd", k_key});
  }
  LawGains g;
  g.kp = r.NonNegativeNumber("kp");
  g.kd = r.PositiveNumber("kd");
  g.k = r.NonNegativeNumber(k_key);
  constexpr double kOpenUnitLo = 1e-6;
  constexpr double kOpenUnitHi = 1.0 - 1e-6;
  if (IsPowerRate(law)) g.alpha = r.NumberIn("alpha", kOpenUnitLo, kOpenUnitHi);
  if (IsFractional(law)) g.beta = r.NumberIn("beta", kOpenUnitLo, kOpenUnitHi);
  return g;
}

FractionalConfig ReadFractional(const YamlReader& r) {
  r.RejectUnknownKeys({"method", "form", "memory_s", "oustaloup_low_radps",
                       "oustaloup_high_radps", "oustaloup_order"});
  FractionalConfig f;
  f.method = r.Choice("method", {"grunwald_letnikov", "oustaloup"}) == "oustaloup"
                 ? FractionalMethod::kOustaloup
                 : FractionalMethod::kGrunwaldLetnikov;
  f.form = r.Choice("form", {"riemann_liouville", "caputo"}, "riemann_liouville") == "caputo"
               ? FractionalForm::kCaputo
               : FractionalForm::kRiemannLiouville;
  f.memory_s = r.PositiveNumber("memory_s", f.memory_s);
  f.oustaloup_low_radps = r.PositiveNumber("oustaloup_low_radps", f.oustaloup_low_radps);
  f.oustaloup_high_radps = r.PositiveNumber("oustaloup_high_radps", f.oustaloup_high_radps);
  if (r.Has("oustaloup_order")) {
    const int order = r.Integer("oustaloup_order");
    if (order < 1 || order > 20) r.Fail("oustaloup_order", "expected an integer in [1, 20]");
    f.oustaloup_order = order;
  }
  if (f.oustaloup_high_radps <= f.oustaloup_low_radps) {
    r.Fail("oustaloup_high_radps", "expected oustaloup_high_radps > oustaloup_low_radps");
  }
  return f;
}

}  // namespace

std::string_view LawName(LawKind law) {
  switch (law) {
    case LawKind::kPdSmc: return "pd_smc";
    case LawKind::kPdSmcModified: return "pd_smc_modified";
    case LawKind::kPdBetaSmc: return "pd_beta_smc";
    case LawKind::kPdBetaSmcModified: return "pd_beta_smc_modified";
  }
  return "unknown";
}

bool IsFractional(LawKind law) {
  return law == LawKind::kPdBetaSmc || law == LawKind::kPdBetaSmcModified;
}

bool IsPowerRate(LawKind law) {
  return law == LawKind::kPdSmcModified || law == LawKind::kPdBetaSmcModified;
}

ControllerConfig LoadControllerConfig(const std::string& path) {
  const YamlReader r = YamlReader::Load(path);
  r.RejectUnknownKeys({"name", "law", "switching", "boundary_layer", "sign_convention",
                       "model_inertia_kgm2", "gains", "fractional"});
  ControllerConfig c;
  c.file = path;
  c.name = r.String("name");
  c.law = ParseLaw(r.Choice("law", {"pd_smc", "pd_smc_modified", "pd_beta_smc",
                                    "pd_beta_smc_modified"}));
  c.gains = ReadGains(r.Child("gains"), c.law);
  c.switching.kind = r.Choice("switching", {"sign", "saturation"}) == "saturation"
                         ? SwitchingKind::kSaturation
                         : SwitchingKind::kSign;
  c.switching.boundary_layer = r.PositiveNumber("boundary_layer", c.switching.boundary_layer);
  c.convention = r.Choice("sign_convention", {"consistent", "paper_literal"}, "consistent") ==
                         "paper_literal"
                     ? SignConvention::kPaperLiteral
                     : SignConvention::kConsistent;
  c.model_inertia_kgm2 = r.Vector3("model_inertia_kgm2");
  if ((c.model_inertia_kgm2.array() <= 0.0).any()) {
    r.Fail("model_inertia_kgm2", "expected three positive numbers");
  }
  if (IsFractional(c.law)) c.fractional = ReadFractional(r.Child("fractional"));
  return c;
}

void SaveControllerConfig(const ControllerConfig& c, const std::string& path,
                          const std::string& comment) {
  std::ostringstream out;
  out << std::setprecision(10);
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << "name: " << c.name << "\n";
  out << "law: " << LawName(c.law) << "\n";
  out << "switching: " << (c.switching.kind == SwitchingKind::kSign ? "sign" : "saturation")
      << "\n";
  out << "boundary_layer: " << c.switching.boundary_layer << "\n";
  out << "sign_convention: "
      << (c.convention == SignConvention::kConsistent ? "consistent" : "paper_literal") << "\n";
  const Eigen::Vector3d& J = c.model_inertia_kgm2;
  out << "model_inertia_kgm2: [" << J.x() << ", " << J.y() << ", " << J.z() << "]\n";
  out << "gains:\n  kp: " << c.gains.kp << "\n  kd: " << c.gains.kd << "\n  "
      << ReachingGainKey(c.law) << ": " << c.gains.k << "\n";
  if (IsFractional(c.law)) out << "  beta: " << c.gains.beta << "\n";
  if (IsPowerRate(c.law)) out << "  alpha: " << c.gains.alpha << "\n";
  if (IsFractional(c.law)) {
    const FractionalConfig& f = c.fractional;
    out << "fractional:\n  method: "
        << (f.method == FractionalMethod::kOustaloup ? "oustaloup" : "grunwald_letnikov")
        << "\n  form: " << (f.form == FractionalForm::kCaputo ? "caputo" : "riemann_liouville")
        << "\n  memory_s: " << f.memory_s << "\n  oustaloup_low_radps: " << f.oustaloup_low_radps
        << "\n  oustaloup_high_radps: " << f.oustaloup_high_radps
        << "\n  oustaloup_order: " << f.oustaloup_order << "\n";
  }
  std::ofstream file(path);
  if (!file) throw std::runtime_error("cannot write controller preset '" + path + "'");
  file << out.str();
  if (!file) throw std::runtime_error("failed writing controller preset '" + path + "'");
}

std::unique_ptr<AttitudeLaw> MakeLaw(const ControllerConfig& c, const Reference& reference,
                                     double control_period_s) {
  if (!(control_period_s > 0.0)) {
    throw std::invalid_argument("control period must be positive, got " +
                                std::to_string(control_period_s));
  }
  LawSetup setup;
  setup.J_B = c.model_inertia_kgm2.asDiagonal();
  setup.reference = reference;
  setup.convention = c.convention;
  setup.switching = c.switching;
  setup.control_period_s = control_period_s;
  setup.fractional = c.fractional;
  const LawGains& g = c.gains;
  switch (c.law) {
    case LawKind::kPdSmc:
      return std::make_unique<PdSmc>(PdSmcGains{g.kp, g.kd, g.k}, setup);
    case LawKind::kPdSmcModified:
      return std::make_unique<PdSmcModified>(PdSmcModifiedGains{g.kp, g.kd, g.k, g.alpha}, setup);
    case LawKind::kPdBetaSmc:
      return std::make_unique<PdBetaSmc>(PdBetaSmcGains{g.kp, g.kd, g.k, g.beta}, setup);
    case LawKind::kPdBetaSmcModified:
      return std::make_unique<PdBetaSmcModified>(
          PdBetaSmcModifiedGains{g.kp, g.kd, g.k, g.beta, g.alpha}, setup);
  }
  throw std::invalid_argument("unknown law");
}

}  // namespace adcs::control
