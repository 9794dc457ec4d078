#include "adcs/wheel/emulator/simulated_wheel.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adcs::wheel {
namespace {

constexpr double kDt_s = 1e-4;
constexpr double kLagTol_Nm = 2e-3;  // explicit Euler at dt = τw / 1000

TEST(SimulatedWheelTest, TorqueFollowsFirstOrderLagAndIntegratesMomentum) {
  // GIVEN a torque-mode wheel (τw = 0.1 s) WHEN 0.5 N m is commanded for one time constant
  const WheelProfile p{};
  SimulatedWheel w(p);
  w.CommandTorque(0.5);
  const int steps = static_cast<int>(std::lround(p.time_constant_s / kDt_s));
  for (int i = 0; i < steps; ++i) w.Step(kDt_s, false);
  // THEN torque = 0.5 (1 − e^−1), momentum = 0.5 (t − τ (1 − e^−t/τ)), speed = h / I_w
  EXPECT_NEAR(w.torque_nm(), 0.5 * (1.0 - std::exp(-1.0)), kLagTol_Nm);
  const double h = 0.5 * (p.time_constant_s - p.time_constant_s * (1.0 - std::exp(-1.0)));
  EXPECT_NEAR(w.momentum_nms(), h, 1e-4);
  EXPECT_DOUBLE_EQ(w.speed_radps(), w.momentum_nms() / p.rotor_inertia_kgm2);
  EXPECT_FALSE(w.limited());
}

TEST(SimulatedWheelTest, LimitsCommandAndHoldsToZero) {
  // GIVEN a wheel commanded 5 N m (limit 1 N m) for 1 s THEN it saturates at 1 N m
  SimulatedWheel w(WheelProfile{});
  w.CommandTorque(5.0);
  for (int i = 0; i < 10000; ++i) w.Step(kDt_s, false);
  EXPECT_NEAR(w.torque_nm(), 1.0, kLagTol_Nm);
  EXPECT_TRUE(w.limited());
  // WHEN held (fail safe) for 1 s THEN the torque decays to ~0 and the momentum stays
  const double h = w.momentum_nms();
  w.Hold();
  for (int i = 0; i < 10000; ++i) w.Step(kDt_s, false);
  EXPECT_NEAR(w.torque_nm(), 0.0, 1e-4);
  EXPECT_GT(w.momentum_nms(), h);
}

TEST(SimulatedWheelTest, SpeedModeTracksReference) {
  // GIVEN a speed-mode wheel WHEN the reference is 1000 rad/s for 3 s THEN it gets there
  WheelProfile p{};
  p.mode = WheelMode::kSpeed;
  SimulatedWheel w(p);
  w.CommandSpeed(1000.0);
  for (int i = 0; i < 30000; ++i) w.Step(kDt_s, false);
  EXPECT_NEAR(w.speed_radps(), 1000.0, 5.0);
}

TEST(SimulatedWheelTest, StuckRotorHasNoMotion) {
  // GIVEN a spinning wheel WHEN the rotor is stuck THEN speed, momentum and torque are 0
  SimulatedWheel w(WheelProfile{});
  w.CommandTorque(0.5);
  for (int i = 0; i < 100; ++i) w.Step(kDt_s, false);
  w.Step(kDt_s, true);
  EXPECT_EQ(w.speed_radps(), 0.0);
  EXPECT_EQ(w.torque_nm(), 0.0);
  EXPECT_EQ(w.momentum_nms(), 0.0);
}

}  // namespace
}  // namespace adcs::wheel
