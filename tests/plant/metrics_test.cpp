// The metric definitions on trajectories whose answers are known.
#include "adcs/plant/metrics.h"

#include <gtest/gtest.h>

#include "adcs/plant/scenario.h"

namespace adcs::plant {
namespace {

Scenario TenSecondScenario() {
  Scenario s;
  s.duration_s = 10.0;
  s.plant_step_s = 0.01;
  s.control_period_s = 0.01;
  s.initial = PlantState({0, 0, 0}, {0.5, 0.5, 0.5, 0.5}, Eigen::Vector3d::Zero(),
                         Eigen::Vector3d::Zero());
  return s;
}

TrajectorySample At(double t, const Eigen::Vector3d& q_e, const Eigen::Vector3d& w_e,
                    const Eigen::Vector3d& torque, const Eigen::Vector3d& S) {
  TrajectorySample s;
  s.t_s = t;
  s.error.q_e = q_e;
  s.error.w_e_radps = w_e;
  s.wheel_torque_applied_nm = torque;
  s.sliding_variable = S;
  return s;
}

TEST(MetricsTest, EffortCostAndSettlingOfAKnownTrajectory) {
  // GIVEN 10 s where q_e = 0.5 on x until 4 s then 0, w_e = 0.1 on y until 2 s, T = (1, 0, 0)
  const Scenario sc = TenSecondScenario();
  MetricsAccumulator m(sc);
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    m.Add(At(t, {t < 4.0 ? 0.5 : 0.0, 0, 0}, {0, t < 2.0 ? 0.1 : 0.0, 0}, {1, 0, 0},
             {t < 3.0 ? 1.0 : 0.0, 0, 0}));
  }
  const Metrics r = m.Finish(sc.initial, 0.0);
  constexpr double kTol = 1e-9;
  // THEN effort = ∫T² = 10, settling is when q_e leaves the band (4 s), and eq. (30) adds up
  EXPECT_NEAR(r.control_effort_n2m2s, 10.0, kTol);
  ASSERT_TRUE(r.settling_time_2pct_s.happened());
  EXPECT_NEAR(*r.settling_time_2pct_s.t_s, 4.0, kTol);
  EXPECT_NEAR(r.ise_rate, 0.01 * 2.0, kTol);
  EXPECT_NEAR(r.cost_eq30,
              0.31 * r.itae_rate + 0.15 * r.effort + 0.18 * r.ise_rate + 0.36 * r.itae_attitude,
              kTol);
  // ITAE(q_e) = ∫0^4 0.5 t dt = 4 (left rectangle: 0.5 · Σ t_k dt, t_k = 0..3.99)
  EXPECT_NEAR(r.itae_attitude, 0.5 * 0.01 * 0.01 * (399.0 * 400.0 / 2.0), kTol);
  // S_x falls below 1e-3 at 3 s; S_y, S_z start at 0 and are reached at once.
  ASSERT_TRUE(r.reaching_time_s.happened());
  EXPECT_NEAR(*r.reaching_time_s.t_s, 3.0, kTol);
  EXPECT_TRUE(ToJson(r)["not_happened"].empty());
}

TEST(MetricsTest, ARunThatEndsOutsideTheBandDidNotSettleAndSaysWhy) {
  // GIVEN 10 s where q_e falls from 0.5 to 0.2 at 4 s and stays there (outside 2 % of 0.5)
  const Scenario sc = TenSecondScenario();
  MetricsAccumulator m(sc);
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    m.Add(At(t, {t < 4.0 ? 0.5 : 0.2, 0, 0}, {0, 0, 0}, {0, 0, 0}, {t < 3.0 ? 1.0 : 0.5, 0, 0}));
  }
  const Metrics r = m.Finish(sc.initial, 0.0);
  // THEN no settling time (not the run's end as a number), and the reason names the error
  EXPECT_FALSE(r.settling_time_2pct_s.happened());
  EXPECT_FALSE(r.settling_time_5pct_s.happened());
  EXPECT_NE(r.settling_time_2pct_s.why_not.find("|q_e|"), std::string::npos);
  // and S_x stays above 1e-3 and above 1 % of S_x(0): neither reaching time happened
  EXPECT_FALSE(r.reaching_time_s.happened());
  EXPECT_NE(r.reaching_time_s.why_not.find("axis x"), std::string::npos);
  EXPECT_FALSE(r.reaching_time_band_s.happened());
  const nlohmann::json j = ToJson(r);
  EXPECT_TRUE(j["values"]["settling_time_2pct_s"].is_null());
  EXPECT_TRUE(j["values"]["reaching_time_band_s"].is_null());
  EXPECT_EQ(j["not_happened"]["settling_time_2pct_s"], r.settling_time_2pct_s.why_not);
  EXPECT_EQ(j["not_happened"].size(), 4u);
}

TEST(MetricsTest, StepsWithoutACommandDoNotCountForTheSlidingVariable) {
  // GIVEN the rig's start: 2 s with no command yet (S = 0, zero torque), then S_x = 2 from the
  // first command, falling to 0.5 at 5 s and to 0 at 7 s
  const Scenario sc = TenSecondScenario();
  MetricsAccumulator m(sc);
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    const double s_x = t < 5.0 ? 2.0 : (t < 7.0 ? 0.5 : 0.0);
    TrajectorySample sample = At(t, {0.5, 0, 0}, {0, 0, 0}, {0, 0, 0}, {t < 2.0 ? 0.0 : s_x, 0, 0});
    sample.commanded = t >= 2.0;
    m.Add(sample);
  }
  const Metrics r = m.Finish(sc.initial, 0.0);
  // THEN the first |S| < 1e-3 is at 7 s (not at t = 0), and the 1 % band is of S(0) = 2, the
  // first command's (not of the 0 before it), left for good at 7 s
  ASSERT_TRUE(r.reaching_time_s.happened());
  EXPECT_NEAR(*r.reaching_time_s.t_s, 7.0, 1e-9);
  ASSERT_TRUE(r.reaching_time_band_s.happened());
  EXPECT_NEAR(*r.reaching_time_band_s.t_s, 7.0, 1e-9);
}

TEST(MetricsTest, ARunWithoutAnyCommandHasNoReachingTime) {
  const Scenario sc = TenSecondScenario();
  MetricsAccumulator m(sc);
  for (int k = 0; k < 1000; ++k) {
    TrajectorySample sample = At(k * 0.01, {0.5, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0});
    sample.commanded = false;
    m.Add(sample);
  }
  const Metrics r = m.Finish(sc.initial, 0.0);
  EXPECT_FALSE(r.reaching_time_s.happened());
  EXPECT_FALSE(r.reaching_time_band_s.happened());
  EXPECT_EQ(r.reaching_time_s.why_not, "no controller command in the run");
}

TEST(MetricsTest, ChatteringCountsSignChangesInsideTheWindow) {
  Scenario sc = TenSecondScenario();
  sc.duration_s = 100.0;
  MetricsAccumulator m(sc);
  // +1, −1 alternating every sample from 0 to 100 s; tiny torques do not count.
  for (int k = 0; k < 10000; ++k) {
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    m.Add(At(k * 0.01, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
             {sign, 1e-4 * sign, 0.0}, Eigen::Vector3d::Zero()));
  }
  // 30 s to 60 s holds 3000 samples: 2999 changes on x, none on y (below 1e-3 N m).
  EXPECT_NEAR(m.Finish(sc.initial, 0.0).chattering_per_s, 2999.0 / 30.0, 1e-9);
}

}  // namespace
}  // namespace adcs::plant
