#pragma once
/// @file
/// A scenario: everything about one run that is not the controller (deploy/scenarios/*.yaml).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "adcs/common/quaternion.h"
#include "adcs/plant/disturbance.h"
#include "adcs/plant/plant_params.h"
#include "adcs/plant/plant_state.h"
#include "adcs/plant/sensor_fault.h"

namespace adcs::plant {

/// Appendix B's inertia perturbation J = (1 + Δx) J0 for t ≥ time_s, seen by the plant only.
struct InertiaStep {
  double delta{0.0};     ///< Δx [-], e.g. 0.4; 0 disables the step.
  double time_s{120.0};  ///< when it happens [s]; 0 means perturbed from the start.
};

struct Scenario {
  std::string name{"nominal"};
  std::string file;                 ///< where it was read from (for the manifest)
  double duration_s{200.0};         ///< [s]
  double plant_step_s{0.001};       ///< RK4 step [s]
  double control_period_s{0.001};   ///< the controller's period, a whole number of steps [s]
  /// True when the file states control_period_s; else the period is the tool's (the rig's
  /// --rate-hz, adcs_sim --rate-hz), one plant step until one is set.
  bool control_period_from_file{false};
  bool renormalize_quaternion{true};
  PlantParams plant;
  PlantState initial;               ///< Table 1: q [0.5 0.5 0.5 0.5], ω [0.02 −0.07 0.05]
  QuatXyzw q_IR{0.0, 0.0, 0.0, 1.0};               ///< desired attitude, scalar last
  Eigen::Vector3d w_IR_B{Eigen::Vector3d::Zero()}; ///< desired rate [rad/s]
  DisturbanceConfig disturbance;
  InertiaStep inertia_step;
  /// Faults at plant_sim's sensor output (sensor_fault.h); the rig in realtime only.
  std::vector<SensorFault> sensor_faults;

  /// Plant steps per control period (control_period_s / plant_step_s, checked whole).
  int StepsPerControlPeriod() const;
  /// Number of control periods in duration_s.
  long ControlPeriods() const;
  /// Runs the controller at `rate_hz`: the period is ControlPeriodS(rate_hz)
  /// (common/control_rate.h, the rig's own). Throws config::ConfigError naming the file and key
  /// when the file states another control_period_s (one file is one run), or when the period
  /// is not a whole number of plant steps or does not divide duration_s.
  void SetControlRate(double rate_hz);
};

/// Reads and validates a scenario file. Throws config::ConfigError naming the file, the key
/// and what was expected.
Scenario LoadScenario(const std::string& path);

}  // namespace adcs::plant
