#include "adcs/control/controller_config.h"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "adcs/config/yaml_reader.h"
#include "adcs/control/law_registry.h"
#include "adcs/control/law_setup.h"

namespace adcs::control {
namespace {

using config::YamlReader;

// A preset's gains: exactly the law's keys (law_registry.h), each in its range.
LawGains ReadGains(const YamlReader& r, const LawInfo& law) {
  std::vector<std::string_view> keys;
  for (const GainSpec& g : law.gains) keys.emplace_back(g.key);
  r.RejectUnknownKeys(keys);
  LawGains gains;
  constexpr double kOpenUnitLo = 1e-6;
  constexpr double kOpenUnitHi = 1.0 - 1e-6;
  for (const GainSpec& g : law.gains) {
    switch (g.range) {
      case GainSpec::Range::kNonNegative: gains.*g.member = r.NonNegativeNumber(g.key); break;
      case GainSpec::Range::kPositive: gains.*g.member = r.PositiveNumber(g.key); break;
      case GainSpec::Range::kOpenUnit:
        gains.*g.member = r.NumberIn(g.key, kOpenUnitLo, kOpenUnitHi);
        break;
    }
  }
  return gains;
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

std::string_view LawName(LawKind law) { return Info(law).name; }
bool IsFractional(LawKind law) { return Info(law).fractional; }
bool IsPowerRate(LawKind law) { return Info(law).power_rate; }

ControllerConfig LoadControllerConfig(const std::string& path) {
  const YamlReader r = YamlReader::Load(path);
  r.RejectUnknownKeys({"name", "law", "switching", "boundary_layer", "sign_convention",
                       "model_inertia_kgm2", "gains", "fractional"});
  ControllerConfig c;
  c.file = path;
  c.name = r.String("name");
  std::vector<std::string_view> names;
  for (const LawInfo& law : Laws()) names.emplace_back(law.name);
  const LawInfo& law = *FindLaw(r.Choice("law", names));
  c.law = law.kind;
  c.gains = ReadGains(r.Child("gains"), law);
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
  out << "gains:\n";
  for (const GainSpec& g : Info(c.law).gains) out << "  " << g.key << ": " << c.gains.*g.member << "\n";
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
  try {
    return Info(c.law).make(c.gains, setup);
  } catch (const std::invalid_argument& e) {
    // The fractional operators check what only the control period shows (the memory in
    // samples): name the preset and its block, as the parser does.
    std::string what = e.what();
    const std::string prefix = "MakeFractionalOperator: ";
    if (what.rfind(prefix, 0) == 0) what = "key 'fractional': " + what.substr(prefix.size());
    throw config::ConfigError(c.file + ": " + what);
  }
}

}  // namespace adcs::control
