#pragma once
/// @file
/// The plant of one scenario: the rigid body with its wheels, the disturbance and the inertia
/// step, advanced one plant step at a time. Shared by the offline simulator and plant_sim.

#include <Eigen/Core>

#include "adcs/plant/disturbance.h"
#include "adcs/plant/rigid_body_plant.h"
#include "adcs/plant/scenario.h"

namespace adcs::plant {

class ScenarioPlant {
 public:
  explicit ScenarioPlant(const Scenario& scenario);

  /// One plant step with the wheel torque command T_w [N m] (before the limit) held.
  /// Records the disturbance and inertia used over that step. Never allocates.
  void Advance(const Eigen::Vector3d& wheel_torque_cmd_nm);

  /// One plant step with the wheels measured on the bus instead of the internal lag model
  /// (eqs. 5 and 8 replaced by the measurement): the wheel state becomes the measured momentum
  /// h_w [N m s] and applied rotor torque ḣ_w [N m] per wheel (body axes), and the body is
  /// integrated with T_c = −ḣ_w held over the step (h_w advances by ḣ_w·dt). The measured torque
  /// is clamped to the plant's wheel torque limit; a NaN torque gives 0 (fail safe), a NaN
  /// momentum keeps the plant's own. Same RK4, disturbance and inertia as Advance. Never allocates.
  void AdvanceWithMeasuredWheels(const Eigen::Vector3d& wheel_torque_nm,
                                 const Eigen::Vector3d& wheel_momentum_nms);

  /// Back to the scenario's initial state at t = 0 (the disturbance replays the same draws).
  void Reset();

  const PlantState& state() const { return state_; }
  /// Time at the start of the next step [s] (k · plant_step_s, no accumulated round-off).
  double time_s() const { return static_cast<double>(step_count_) * scenario_.plant_step_s; }
  long step_count() const { return step_count_; }
  /// The disturbance torque [N m] and the true inertia [kg m²] that the step starting now uses.
  Eigen::Vector3d DisturbanceNow();
  Eigen::Matrix3d InertiaNow() const;
  /// What the last Advance used.
  const Eigen::Vector3d& last_disturbance_nm() const { return last_disturbance_nm_; }
  const Eigen::Matrix3d& last_inertia_B() const { return last_inertia_B_; }
  const RigidBodyPlant& plant() const { return plant_; }
  const Scenario& scenario() const { return scenario_; }

 private:
  Scenario scenario_;
  RigidBodyPlant plant_;
  UniformDisturbance disturbance_;
  PlantState state_;
  long step_count_{0};
  Eigen::Vector3d last_disturbance_nm_{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d last_inertia_B_{Eigen::Matrix3d::Identity()};

  void StepWith(const Eigen::Vector3d& wheel_torque_cmd_nm);
};

}  // namespace adcs::plant
