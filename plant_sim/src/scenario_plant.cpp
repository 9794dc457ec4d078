#include "adcs/plant/scenario_plant.h"

#include <cmath>

#include "adcs/common/wheel_model.h"

namespace adcs::plant {

ScenarioPlant::ScenarioPlant(const Scenario& scenario)
    : scenario_(scenario),
      plant_(scenario.plant, scenario.renormalize_quaternion),
      disturbance_(scenario.disturbance),
      state_(scenario.initial),
      last_inertia_B_(scenario.plant.J0_B) {}

void ScenarioPlant::Reset() {
  disturbance_ = UniformDisturbance(scenario_.disturbance);
  state_ = scenario_.initial;
  step_count_ = 0;
  last_disturbance_nm_.setZero();
  last_inertia_B_ = scenario_.plant.J0_B;
}

Eigen::Matrix3d ScenarioPlant::InertiaNow() const {
  constexpr double kTimeTol_s = 1e-9;
  const InertiaStep& step = scenario_.inertia_step;
  const bool perturbed = step.delta != 0.0 && time_s() >= step.time_s - kTimeTol_s;
  return perturbed ? Eigen::Matrix3d((1.0 + step.delta) * scenario_.plant.J0_B)
                   : scenario_.plant.J0_B;
}

Eigen::Vector3d ScenarioPlant::DisturbanceNow() { return disturbance_.At(time_s()); }

void ScenarioPlant::Advance(const Eigen::Vector3d& wheel_torque_cmd_nm) {
  StepWith(wheel_torque_cmd_nm);
}

void ScenarioPlant::AdvanceWithMeasuredWheels(const Eigen::Vector3d& wheel_torque_nm,
                                              const Eigen::Vector3d& wheel_momentum_nms) {
  // With ḣ_w equal to the (limited) command, eq. (5) gives d(ḣ_w)/dt = 0 in every RK4 stage,
  // so the measured torque is held exactly over the step by the same integrator.
  Eigen::Vector3d held_nm;
  for (int i = 0; i < 3; ++i) {
    held_nm(i) = LimitWheelTorque(wheel_torque_nm(i), scenario_.plant.wheel_torque_limit_nm);
    if (!std::isnan(wheel_momentum_nms(i))) state_.h_w_B()(i) = wheel_momentum_nms(i);
  }
  state_.hdot_w_B() = held_nm;
  StepWith(held_nm);
}

void ScenarioPlant::StepWith(const Eigen::Vector3d& wheel_torque_cmd_nm) {
  PlantInputs inputs;
  inputs.wheel_torque_cmd_nm = wheel_torque_cmd_nm;
  inputs.disturbance_torque_nm = DisturbanceNow();
  inputs.J_B = InertiaNow();
  state_ = plant_.Step(state_, inputs, scenario_.plant_step_s);
  last_disturbance_nm_ = inputs.disturbance_torque_nm;
  last_inertia_B_ = inputs.J_B;
  ++step_count_;
}

}  // namespace adcs::plant
