// ScenarioPlant with the wheels measured on the bus (plant_sim --wheel-source bus): the body
// integrated with the measured wheel torque held over each step instead of the lag model.
#include "adcs/plant/scenario_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "allocation_counter.h"

namespace adcs::plant {
namespace {

/// Table 1's scenario without disturbance or inertia step, 1 ms plant step.
Scenario QuietScenario() {
  Scenario s;
  s.disturbance.enabled = false;
  s.inertia_step.delta = 0.0;
  return s;
}

/// A scenario starting at rest, identity attitude, wheels at rest.
Scenario AtRestScenario() {
  Scenario s = QuietScenario();
  s.initial = PlantState(Eigen::Vector3d::Zero(), {0.0, 0.0, 0.0, 1.0}, Eigen::Vector3d::Zero(),
                         Eigen::Vector3d::Zero());
  return s;
}

/// A wheel command that keeps the lag moving: a slow sine per axis [N m], inside the limit.
Eigen::Vector3d VaryingCommand(double t_s) {
  return {0.6 * std::sin(0.5 * t_s), -0.4 * std::cos(0.3 * t_s), 0.8 * std::sin(0.2 * t_s + 1.0)};
}

TEST(ScenarioPlantMeasuredWheelsTest, MeasuredModelTorqueReproducesTheModelTrajectory) {
  // GIVEN two plants of Table 1's scenario: one with its own wheel model, one fed each step
  // with the model's wheel torque and momentum as if measured on the bus
  constexpr double kDuration_s = 20.0;
  constexpr double kRateTol_radps = 1e-5;   // the held torque vs the lag within one 1 ms step
  constexpr double kQuatTol = 1e-4;
  constexpr double kMomentumTol_nms = 1e-9; // the measurement overwrites the wheel state
  const Scenario scenario = QuietScenario();
  ScenarioPlant model(scenario);
  ScenarioPlant measured(scenario);
  const long steps = std::lround(kDuration_s / scenario.plant_step_s);
  double max_rate_diff_radps = 0.0;
  double max_quat_diff = 0.0;
  // WHEN both are advanced for 20 s under a varying command
  for (long k = 0; k < steps; ++k) {
    const Eigen::Vector3d torque_nm = model.state().hdot_w_B();
    const Eigen::Vector3d momentum_nms = model.state().h_w_B();
    model.Advance(VaryingCommand(model.time_s()));
    measured.AdvanceWithMeasuredWheels(torque_nm, momentum_nms);
    max_rate_diff_radps = std::max(
        max_rate_diff_radps, (model.state().w_IB_B() - measured.state().w_IB_B()).norm());
    max_quat_diff = std::max(max_quat_diff, (model.state().q_IB() - measured.state().q_IB()).norm());
  }
  // THEN body rate and attitude agree closely all along, and so does the wheel momentum
  EXPECT_LT(max_rate_diff_radps, kRateTol_radps);
  EXPECT_LT(max_quat_diff, kQuatTol);
  EXPECT_NEAR((model.state().h_w_B() - measured.state().h_w_B()).norm(), 0.0,
              1e-3 * scenario.plant_step_s + kMomentumTol_nms);
  EXPECT_EQ(measured.step_count(), steps);
  // AND the run was not trivial: the body rate changed by far more than the tolerance
  EXPECT_GT((measured.state().w_IB_B() - scenario.initial.w_IB_B()).norm(), 100.0 * kRateTol_radps);
}

TEST(ScenarioPlantMeasuredWheelsTest, ConstantMeasuredTorqueGivesTheExpectedRateChange) {
  // GIVEN a satellite at rest and wheel x measured applying a constant 0.2 N m to its rotor
  constexpr double kTorque_nm = 0.2;
  constexpr double kDuration_s = 5.0;
  constexpr double kRateTol_radps = 1e-9;
  const Scenario scenario = AtRestScenario();
  ScenarioPlant plant(scenario);
  const long steps = std::lround(kDuration_s / scenario.plant_step_s);
  // WHEN it is advanced 5 s with that torque and the momentum it builds up, h_w = τ·t
  for (long k = 0; k < steps; ++k) {
    plant.AdvanceWithMeasuredWheels({kTorque_nm, 0.0, 0.0}, {kTorque_nm * plant.time_s(), 0.0, 0.0});
  }
  // THEN the body spins the other way about x at ω_x = −τ·t / J_xx, and not about y or z
  const double expected_radps = -kTorque_nm * kDuration_s / scenario.plant.J0_B(0, 0);
  EXPECT_NEAR(plant.state().w_IB_B()(0), expected_radps, kRateTol_radps);
  EXPECT_NEAR(plant.state().w_IB_B()(1), 0.0, kRateTol_radps);
  EXPECT_NEAR(plant.state().w_IB_B()(2), 0.0, kRateTol_radps);
  // AND the wheel momentum ends at τ·t (total momentum conserved)
  EXPECT_NEAR(plant.state().h_w_B()(0), kTorque_nm * kDuration_s, 1e-9);
}

TEST(ScenarioPlantMeasuredWheelsTest, OutOfLimitMeasuredTorqueIsClampedAndNanIsZero) {
  // GIVEN a satellite at rest, and a measurement of 5 N m on x (beyond the 1 N m limit), NaN on y
  constexpr double kDuration_s = 1.0;
  constexpr double kRateTol_radps = 1e-9;
  const Scenario scenario = AtRestScenario();
  ScenarioPlant plant(scenario);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const long steps = std::lround(kDuration_s / scenario.plant_step_s);
  // WHEN it is advanced for 1 s with that measurement (momentum NaN: the plant keeps its own)
  for (long k = 0; k < steps; ++k) plant.AdvanceWithMeasuredWheels({5.0, nan, 0.0}, {nan, nan, nan});
  // THEN x felt the limit, −1 N m · t / J_xx, and y felt nothing
  const double limit = scenario.plant.wheel_torque_limit_nm;
  EXPECT_NEAR(plant.state().w_IB_B()(0), -limit * kDuration_s / scenario.plant.J0_B(0, 0),
              kRateTol_radps);
  EXPECT_NEAR(plant.state().w_IB_B()(1), 0.0, kRateTol_radps);
  EXPECT_NEAR(plant.state().h_w_B()(0), limit * kDuration_s, 1e-9);
  EXPECT_TRUE(plant.state().vector().allFinite());
}

TEST(ScenarioPlantMeasuredWheelsTest, MeasuredStepDoesNotAllocate) {
  // GIVEN a plant of Table 1's scenario
  ScenarioPlant plant(QuietScenario());
  // WHEN it takes 1000 measured-wheel steps
  const test_support::AllocationCounter allocations;
  for (int k = 0; k < 1000; ++k) plant.AdvanceWithMeasuredWheels({0.1, -0.2, 0.3}, {0.0, 0.0, 0.0});
  // THEN nothing was allocated on the heap
  EXPECT_EQ(allocations.count(), 0);
}

}  // namespace
}  // namespace adcs::plant
