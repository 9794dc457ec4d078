#pragma once
/// @file
/// The metrics of one run, computed from the truth at every plant step: settling and reaching
/// times, control effort, the eq. (30) cost, chattering, final errors, momentum drift. Each
/// definition is written next to its number in the JSON (ToJson) and in plant_sim/README.md.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "adcs/common/attitude_error.h"
#include "adcs/plant/plant_state.h"
#include "adcs/plant/scenario.h"
#include "adcs/plant/scenario_plant.h"

namespace adcs::plant {

/// What the plant and the controller did over one plant step starting at t_s.
struct TrajectorySample {
  double t_s{0.0};
  PlantState state;                                           ///< at t_s
  Eigen::Vector3d wheel_torque_cmd_nm{Eigen::Vector3d::Zero()};     ///< T_w as commanded
  Eigen::Vector3d wheel_torque_applied_nm{Eigen::Vector3d::Zero()}; ///< T_w after the ±limit
  Eigen::Vector3d sliding_variable{Eigen::Vector3d::Zero()};        ///< S from the controller
  Eigen::Vector3d disturbance_nm{Eigen::Vector3d::Zero()};          ///< T_d over the step
  AttitudeError error;                                        ///< truth error vs the reference
  /// S is the law's, from a command in force over the step. False in the rig before the first
  /// command, while the plant holds zero torque for want of a fresh one, and under a safe-mode
  /// command (S is then 0, not the law's); the S-based metrics skip such steps.
  bool commanded{true};
};

/// The sample for the step the plant is about to take with `wheel_torque_cmd_nm` held.
TrajectorySample SampleBeforeStep(ScenarioPlant& plant, const Eigen::Vector3d& wheel_torque_cmd_nm,
                                  const Eigen::Vector3d& sliding_variable);

/// Eq. (30)'s weights C0..C3 on ITAE(ω_e), ∫T², ISE(ω_e), ITAE(q_e).
struct CostWeights {
  double itae_rate{0.31};
  double effort{0.15};
  double ise_rate{0.18};
  double itae_attitude{0.36};
};

/// The time of an event of the run [s], or, when it did not happen, why not.
struct EventTime {
  std::optional<double> t_s;
  std::string why_not;  ///< set when !t_s

  static EventTime At(double t) { return {t, {}}; }
  static EventTime Not(std::string why) { return {std::nullopt, std::move(why)}; }
  bool happened() const { return t_s.has_value(); }
};

struct Metrics {
  /// Not happened when the errors are still outside the band at the run's last step.
  EventTime settling_time_2pct_s;
  EventTime settling_time_5pct_s;
  /// Max over axes of the first time |S_i| < 1e-3 (commanded steps only; S(0) is the first
  /// command's); not happened if some axis never got there.
  EventTime reaching_time_s;
  /// Max over axes of the last exit of |S_i| from 1 % of |S_i(0)|; not happened if some axis is
  /// still outside at the last commanded step.
  EventTime reaching_time_band_s;
  double control_effort_n2m2s{0.0};
  double cost_eq30{0.0};
  double itae_rate{0.0}, effort{0.0}, ise_rate{0.0}, itae_attitude{0.0};  ///< eq. (30) terms
  double chattering_per_s{0.0};
  double final_attitude_error_deg{0.0};
  double final_rate_error_radps{0.0};
  double max_momentum_drift_nms{0.0};
  double max_wheel_speed_radps{0.0};
  double max_abs_sliding_variable_end{0.0};
  double simulated_s{0.0};
  double wall_time_s{0.0};
};

/// Streams samples (one per plant step, in time order) and finishes into Metrics. Allocates
/// once, in the constructor, for the whole run; Add never allocates.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const Scenario& scenario, CostWeights weights = {});

  void Add(const TrajectorySample& sample);
  /// The state at the end of the run (t = duration); closes the integrals.
  Metrics Finish(const PlantState& final_state, double wall_time_s) const;

 private:
  Scenario scenario_;
  CostWeights weights_;
  double dt_s_;
  long count_{0};
  // Per-sample envelopes for the settling time, whose band depends on the whole run.
  std::vector<float> max_abs_q_e_;
  std::vector<float> max_abs_w_e_;
  long commanded_count_{0};
  double last_commanded_t_s_{0.0};
  Eigen::Vector3d s0_abs_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d first_reach_s_{Eigen::Vector3d::Constant(-1.0)};
  Eigen::Vector3d last_band_exit_s_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d last_sign_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d last_abs_s_{Eigen::Vector3d::Zero()};
  long sign_changes_{0};
  double itae_rate_{0.0}, effort_{0.0}, ise_rate_{0.0}, itae_attitude_{0.0};
  Eigen::Vector3d momentum0_I_{Eigen::Vector3d::Zero()};
  double max_momentum_drift_{0.0};
  double max_wheel_speed_{0.0};
  double max_abs_q_e0_{0.0};
};

/// {"values": {...}, "definitions": {...}, "not_happened": {...}} with units in the keys; an
/// event that did not happen is null in "values" and has its reason in "not_happened".
nlohmann::json ToJson(const Metrics& m);

}  // namespace adcs::plant
