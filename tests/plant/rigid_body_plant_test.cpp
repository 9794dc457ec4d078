// Physics of eq. (9): momentum conservation, |q| = 1, the torque-free axisymmetric spin, the
// wheel lag and limit, and no allocation in a step.
#include "adcs/plant/rigid_body_plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.h"

namespace adcs::plant {
namespace {

constexpr double kDt_s = 1e-3;

PlantState TableOneState() {
  return PlantState({0.02, -0.07, 0.05}, {0.5, 0.5, 0.5, 0.5}, Eigen::Vector3d::Zero(),
                    Eigen::Vector3d::Zero());
}

PlantState Propagate(const RigidBodyPlant& plant, PlantState x, const PlantInputs& u,
                     double duration_s) {
  const long steps = std::lround(duration_s / kDt_s);
  for (long k = 0; k < steps; ++k) x = plant.Step(x, u, kDt_s);
  return x;
}

TEST(RigidBodyPlantTest, InertialMomentumAndQuaternionNormConservedWithoutControl) {
  // GIVEN Table 1's tumbling satellite with wheels holding a momentum bias, no control, no T_d,
  // and no renormalisation of q (so |q| measures the integrator itself)
  const PlantParams params;
  const RigidBodyPlant plant(params, /*renormalize_quaternion=*/false);
  PlantState x0 = TableOneState();
  x0.h_w_B() << 0.3, -0.2, 0.1;
  PlantInputs u;
  u.J_B = params.J0_B;
  const Eigen::Vector3d H0_I = RigidBodyPlant::InertialMomentum(x0, u.J_B);
  // WHEN it is propagated for 200 s at 1 ms
  const PlantState x = Propagate(plant, x0, u, 200.0);
  // THEN momentum in I is conserved and |q| stays 1 (achieved: ~1e-13 relative, see
  // plant_sim/README.md, "Physics checks")
  constexpr double kMomentumRelTol = 1e-10;
  constexpr double kNormTol = 1e-10;
  const Eigen::Vector3d H_I = RigidBodyPlant::InertialMomentum(x, u.J_B);
  EXPECT_LT((H_I - H0_I).norm() / H0_I.norm(), kMomentumRelTol);
  EXPECT_LT(std::abs(x.q_IB().norm() - 1.0), kNormTol);
}

TEST(RigidBodyPlantTest, TorqueFreeAxisymmetricSpinMatchesClosedForm) {
  // GIVEN J = diag(I1, I1, I3) spinning at Ω about z with a transverse rate a about x
  PlantParams params;
  constexpr double I1 = 60.0, I3 = 100.0, a = 0.05, Omega = 0.3;
  params.J0_B = Eigen::Vector3d(I1, I1, I3).asDiagonal();
  const RigidBodyPlant plant(params);
  PlantInputs u;
  u.J_B = params.J0_B;
  const PlantState x0({a, 0.0, Omega}, {0, 0, 0, 1}, Eigen::Vector3d::Zero(),
                      Eigen::Vector3d::Zero());
  // WHEN it is propagated for 100 s
  constexpr double kT_s = 100.0;
  const PlantState x = Propagate(plant, x0, u, kT_s);
  // THEN the transverse rate rotates at λ = (I3 − I1) Ω / I1 in B and ω_z stays Ω
  const double lambda = (I3 - I1) * Omega / I1;
  constexpr double kRateTol_radps = 1e-10;
  EXPECT_NEAR(x.w_IB_B()(0), a * std::cos(lambda * kT_s), kRateTol_radps);
  EXPECT_NEAR(x.w_IB_B()(1), a * std::sin(lambda * kT_s), kRateTol_radps);
  EXPECT_NEAR(x.w_IB_B()(2), Omega, kRateTol_radps);
}

TEST(RigidBodyPlantTest, WheelTorqueFollowsFirstOrderLagAndLimit) {
  // GIVEN a satellite at rest, wheel commands of 0.5 N m, −3 N m (beyond the limit) and NaN
  const PlantParams params;
  const RigidBodyPlant plant(params);
  PlantInputs u;
  u.J_B = params.J0_B;
  u.wheel_torque_cmd_nm << 0.5, -3.0, std::nan("");
  PlantState x;
  // WHEN it is propagated, THEN ḣ_w = T(1 − e^(−t/τw)) with T limited to ±1 N m, NaN → 0,
  // and the body feels T_c = −ḣ_w
  constexpr double kTorqueTol_nm = 1e-9;
  for (const double t : {0.05, 0.1, 0.3, 1.0}) {
    x = Propagate(plant, PlantState(), u, t);
    const double lag = 1.0 - std::exp(-t / params.wheel_time_constant_s);
    EXPECT_NEAR(x.hdot_w_B()(0), 0.5 * lag, kTorqueTol_nm) << "t = " << t;
    EXPECT_NEAR(x.hdot_w_B()(1), -1.0 * lag, kTorqueTol_nm) << "t = " << t;
    EXPECT_EQ(x.hdot_w_B()(2), 0.0);
    EXPECT_TRUE(RigidBodyPlant::BodyControlTorque(x).isApprox(-x.hdot_w_B()));
  }
}

TEST(RigidBodyPlantTest, StepDoesNotAllocate) {
  const PlantParams params;
  const RigidBodyPlant plant(params);
  PlantInputs u;
  u.J_B = params.J0_B;
  u.wheel_torque_cmd_nm << 0.1, 0.2, 0.3;
  PlantState x = TableOneState();
  const test_support::AllocationCounter allocations;
  for (int k = 0; k < 1000; ++k) x = plant.Step(x, u, kDt_s);
  EXPECT_EQ(allocations.count(), 0);
}

}  // namespace
}  // namespace adcs::plant
