// With the torque limit and the wheel lag (almost) removed, Ṡ is the reaching law exactly, so
// the reaching time per axis has a closed form (controller/SIGNS.md):
//   PD-SMC:          t_i(ε) = (|S_i(0)| − ε) J_i / (K_D K)
//   power-rate law:  t_i(ε) = (|S_i(0)|^(1−α) − ε^(1−α)) / (K_m (1 − α))
// where ε is the band |S_i| < ε that counts as reached.
#include <gtest/gtest.h>

#include <cmath>

#include "adcs/control/controller_config.h"
#include "adcs/offline/closed_loop.h"
#include "adcs/plant/scenario.h"
#include "adcs/plant/scenario_plant.h"

namespace adcs {
namespace {

const std::string kDeploy = std::string(ADCS_SOURCE_DIR) + "/deploy/";
constexpr double kEpsilon = 1e-3;

// Nominal scenario with an ideal actuator: no limit, τw = 1 ms, plant and control at 0.1 ms.
plant::Scenario IdealActuatorScenario(double duration_s) {
  plant::Scenario sc = plant::LoadScenario(kDeploy + "scenarios/nominal.yaml");
  sc.plant.wheel_torque_limit_nm = 1e9;
  sc.plant.wheel_time_constant_s = 1e-3;
  sc.plant_step_s = 1e-4;
  sc.control_period_s = 1e-4;
  sc.duration_s = duration_s;
  return sc;
}

// First time each |S_i| < ε, and S(0).
struct Reaching {
  Eigen::Vector3d S0;
  Eigen::Vector3d t_s{Eigen::Vector3d::Constant(-1.0)};
};

Reaching MeasureReaching(const plant::Scenario& sc, const std::string& preset) {
  const control::ControllerConfig c =
      control::LoadControllerConfig(kDeploy + "controllers/" + preset + ".yaml");
  const auto law = control::MakeLaw(c, offline::ReferenceOf(sc), sc.control_period_s);
  plant::ScenarioPlant plant(sc);
  Reaching r;
  for (long k = 0; k < sc.ControlPeriods(); ++k) {
    const control::ControlOutput out = law->Update(offline::MeasurementOf(plant.state()));
    if (k == 0) r.S0 = out.sliding_variable;
    for (int i = 0; i < 3; ++i) {
      if (r.t_s(i) < 0.0 && std::abs(out.sliding_variable(i)) < kEpsilon) r.t_s(i) = plant.time_s();
    }
    plant.Advance(out.wheel_torque_cmd_nm);
  }
  return r;
}

// The actuator lag and the sampling delay the closed forms ignore, ~ a few τw.
constexpr double kReachTol_s = 0.02;

TEST(ReachingTimeTest, PdSmcMatchesClosedForm) {
  const plant::Scenario sc = IdealActuatorScenario(36.0);
  const control::ControllerConfig c = control::LoadControllerConfig(kDeploy + "controllers/pd_smc.yaml");
  const Reaching r = MeasureReaching(sc, "pd_smc");
  for (int i = 0; i < 3; ++i) {
    const double J_i = sc.plant.J0_B(i, i);
    const double expected = (std::abs(r.S0(i)) - kEpsilon) * J_i / (c.gains.kd * c.gains.k);
    EXPECT_NEAR(r.t_s(i), expected, kReachTol_s) << "axis " << i;
  }
}

TEST(ReachingTimeTest, PowerRateLawMatchesClosedForm) {
  const plant::Scenario sc = IdealActuatorScenario(20.0);
  const control::ControllerConfig c =
      control::LoadControllerConfig(kDeploy + "controllers/pd_smc_modified.yaml");
  const Reaching r = MeasureReaching(sc, "pd_smc_modified");
  const double a = c.gains.alpha;
  for (int i = 0; i < 3; ++i) {
    const double expected = (std::pow(std::abs(r.S0(i)), 1.0 - a) - std::pow(kEpsilon, 1.0 - a)) /
                            (c.gains.k * (1.0 - a));
    EXPECT_NEAR(r.t_s(i), expected, kReachTol_s) << "axis " << i;
  }
}

}  // namespace
}  // namespace adcs
