#pragma once
/// @file
/// A controller preset (deploy/controllers/*.yaml): which law, its gains, the switching
/// function, the sign convention, the inertia model and the fractional operators. Read once
/// at start-up by the offline simulator, the tuner and the real-time controller alike.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "adcs/control/attitude_law.h"
#include "adcs/control/fractional/fractional_operator.h"
#include "adcs/control/sliding_mode.h"

namespace adcs::control {

enum class LawKind { kPdSmc, kPdSmcModified, kPdBetaSmc, kPdBetaSmcModified };

/// "pd_smc", "pd_smc_modified", "pd_beta_smc", "pd_beta_smc_modified".
std::string_view LawName(LawKind law);
bool IsFractional(LawKind law);
bool IsPowerRate(LawKind law);

/// The gains of every law in one flat set. `k` is the law's reaching gain: K (eq. 19), K_m
/// (eq. 27), K_f (eq. 25) or K_mf (eq. 29). alpha is used by the power-rate laws, beta by the
/// fractional ones.
struct LawGains {
  double kp{0.0};
  double kd{0.0};
  double k{0.0};
  double alpha{0.5};
  double beta{0.5};
};

struct ControllerConfig {
  std::string name;  ///< e.g. "pd_smc_sat"
  std::string file;  ///< where it was read from
  LawKind law{LawKind::kPdSmc};
  LawGains gains;
  SwitchingFunction switching;
  SignConvention convention{SignConvention::kConsistent};
  /// The controller's inertia model J0, diagonal, in B [kg m²].
  Eigen::Vector3d model_inertia_kgm2{50.0, 75.0, 100.0};
  FractionalConfig fractional;
};

/// Reads and validates a preset. Throws config::ConfigError naming file, key and expectation
/// (unknown law, missing gain, β or α outside (0, 1), K_D <= 0, ...).
ControllerConfig LoadControllerConfig(const std::string& path);

/// Writes a preset that LoadControllerConfig reads back to the same values (the tuner's output).
/// `comment` goes at the top of the file as '#' lines. Throws std::runtime_error on I/O failure.
void SaveControllerConfig(const ControllerConfig& config, const std::string& path,
                          const std::string& comment = "");

/// Builds the law for a control period [s] and reference. Throws config::ConfigError naming the
/// preset file for a combination the law cannot run (e.g. a fractional memory too long for the
/// period), std::invalid_argument for a period that is not positive.
std::unique_ptr<AttitudeLaw> MakeLaw(const ControllerConfig& config, const Reference& reference,
                                     double control_period_s);

}  // namespace adcs::control
