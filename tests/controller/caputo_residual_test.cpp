// With Caputo's derivative (eq. 21) in the PD^β surface and ω_e(0) ≠ 0, S = 0 holds the
// attitude at an offset that decays only like t^−β (controller/FRACTIONAL.md):
//   q_e(t) ≈ (K_D / 2K_P) ω_e(0) t^−β / Γ(1 − β)
// while the initial-value-free (Riemann–Liouville) form converges.
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/control/controller_config.h"
#include "adcs/offline/closed_loop.h"
#include "adcs/plant/scenario.h"
#include "adcs/plant/scenario_plant.h"

namespace adcs {
namespace {

const std::string kDeploy = std::string(ADCS_SOURCE_DIR) + "/deploy/";

TEST(CaputoResidualTest, OffsetMatchesClosedFormAndRiemannLiouvilleConverges) {
  // GIVEN Table 3's PD^β-SMC with the modified law (β = 0.1065, K_D = 34), Caputo form with a
  // memory as long as the run (no short-memory freezing), control at 100 Hz
  plant::Scenario sc = plant::LoadScenario(kDeploy + "scenarios/nominal.yaml");
  sc.control_period_s = 0.01;
  control::ControllerConfig c =
      control::LoadControllerConfig(kDeploy + "controllers/pd_beta_smc_modified.yaml");
  c.fractional.method = control::FractionalMethod::kGrunwaldLetnikov;
  c.fractional.memory_s = sc.duration_s;
  c.fractional.form = control::FractionalForm::kCaputo;
  const auto law = control::MakeLaw(c, offline::ReferenceOf(sc), sc.control_period_s);
  plant::ScenarioPlant plant(sc);
  const Eigen::Vector3d w0 = sc.initial.w_IB_B();
  const double scale = c.gains.kd / (2.0 * c.gains.kp) / std::tgamma(1.0 - c.gains.beta);
  // WHEN it runs, THEN at late times q_e follows the closed-form offset on every axis
  constexpr double kRelTol = 0.15;
  for (long k = 0; k < sc.ControlPeriods(); ++k) {
    const control::ControlOutput out = law->Update(offline::MeasurementOf(plant.state()));
    const double t = plant.time_s();
    if (k >= 10000 && k % 5000 == 0) {  // t = 100, 150 s: the asymptotic regime
      const Eigen::Vector3d expected = scale * w0 * std::pow(t, -c.gains.beta);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(out.q_e(i), expected(i), kRelTol * std::abs(expected(i)))
            << "axis " << i << " at t = " << t;
      }
    }
    for (int j = 0; j < sc.StepsPerControlPeriod(); ++j) plant.Advance(out.wheel_torque_cmd_nm);
  }
  const double caputo_final_q_e = plant.state().q_IB().head<3>().norm();
  // AND the initial-value-free form, same memory, leaves a far smaller error (with the shipped
  // 10 s memory it settles fully: ConvergenceTest)
  c.fractional.form = control::FractionalForm::kRiemannLiouville;
  const auto rl = control::MakeLaw(c, offline::ReferenceOf(sc), sc.control_period_s);
  plant::ScenarioPlant rl_plant(sc);
  for (long k = 0; k < sc.ControlPeriods(); ++k) {
    const control::ControlOutput out = rl->Update(offline::MeasurementOf(rl_plant.state()));
    for (int j = 0; j < sc.StepsPerControlPeriod(); ++j) rl_plant.Advance(out.wheel_torque_cmd_nm);
  }
  EXPECT_LT(rl_plant.state().q_IB().head<3>().norm(), 0.1 * caputo_final_q_e);
}

}  // namespace
}  // namespace adcs
