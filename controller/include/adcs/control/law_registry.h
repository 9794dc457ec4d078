#pragma once
/// @file
/// The one list of the control laws: for each, its preset name, its label in tables, its gains
/// (preset key, unit, Table 2's search band) and its factory. The preset parser, the tuner's
/// search space, the paper report and MakeLaw all read it; a new law is its own files plus one
/// entry here (and its LawKind).

#include <memory>
#include <span>
#include <string_view>

#include "adcs/control/attitude_law.h"
#include "adcs/control/controller_config.h"
#include "adcs/control/law_setup.h"

namespace adcs::control {

/// One gain of a law as a preset and the tuner see it.
struct GainSpec {
  /// Key under `gains:` in a preset ("kp", "kd", "k", "km", "kf", "kmf", "beta", "alpha").
  const char* key;
  /// The LawGains member it sets, by name ("kp", "kd", "k", "beta", "alpha"): the tuner's name.
  const char* field;
  double LawGains::*member;
  /// Unit, as in the law's equation ("1" = none).
  const char* unit;
  /// Table 2's search band [unit] (with the choices in tuning/parameter_space.h).
  double lower;
  double upper;
  /// What a preset may hold: >= 0, > 0, or inside (0, 1).
  enum class Range { kNonNegative, kPositive, kOpenUnit } range;
};

struct LawInfo {
  LawKind kind;
  const char* name;   ///< the preset's `law:` ("pd_smc", ...)
  const char* label;  ///< in the paper's tables ("PD-SMC", ...)
  bool fractional;    ///< D^β in S (PD^β laws): a `fractional:` block
  bool power_rate;    ///< |S|^α in the reaching law (the "modified" laws)
  std::span<const GainSpec> gains;  ///< in the tuner's order (paper Section 3.3)
  std::unique_ptr<AttitudeLaw> (*make)(const LawGains& gains, const LawSetup& setup);
};

/// Every law, in LawKind order.
std::span<const LawInfo> Laws();
const LawInfo& Info(LawKind law);
/// The law of that preset name, or nullptr.
const LawInfo* FindLaw(std::string_view name);

}  // namespace adcs::control
