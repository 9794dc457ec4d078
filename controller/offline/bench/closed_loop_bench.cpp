// Speed of the offline closed loop: one plant step, one control step of each law, and whole
// runs of 200 s and 2000 s at 1 kHz (per-step cost must stay flat as simulated time grows).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "adcs/control/controller_config.h"
#include "adcs/control/law_registry.h"
#include "adcs/offline/closed_loop.h"
#include "adcs/plant/rigid_body_plant.h"
#include "adcs/plant/scenario.h"

namespace {

const std::string kDeploy = std::string(ADCS_SOURCE_DIR) + "/deploy/";

// The sgn preset of each law: deploy/controllers/<law>.yaml (law_registry.h).
std::string Preset(std::int64_t i) {
  return adcs::control::Laws()[static_cast<std::size_t>(i)].name;
}
const auto kLastLaw = static_cast<std::int64_t>(adcs::control::Laws().size()) - 1;

void PlantStep(benchmark::State& state) {
  const adcs::plant::PlantParams params;
  const adcs::plant::RigidBodyPlant plant(params);
  adcs::plant::PlantInputs u;
  u.J_B = params.J0_B;
  u.wheel_torque_cmd_nm << 0.1, -0.2, 0.3;
  adcs::plant::PlantState x({0.02, -0.07, 0.05}, {0.5, 0.5, 0.5, 0.5}, Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::Zero());
  for (auto _ : state) {
    x = plant.Step(x, u, 1e-3);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(PlantStep);

void LawStep(benchmark::State& state) {
  const std::string preset = Preset(state.range(0));
  state.SetLabel(preset);
  const auto config = adcs::control::LoadControllerConfig(kDeploy + "controllers/" + preset + ".yaml");
  const auto law = adcs::control::MakeLaw(config, {}, 1e-3);
  adcs::control::ControlInput in;
  in.q_IB << 0.5, 0.5, 0.5, 0.5;
  in.w_IB_B << 0.02, -0.07, 0.05;
  for (auto _ : state) {
    const auto out = law->Update(in);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(LawStep)->DenseRange(0, kLastLaw);

// A whole nominal run; range(1) is the simulated duration [s].
void ClosedLoopRun(benchmark::State& state) {
  const std::string preset = Preset(state.range(0));
  adcs::plant::Scenario sc = adcs::plant::LoadScenario(kDeploy + "scenarios/nominal.yaml");
  sc.duration_s = static_cast<double>(state.range(1));
  state.SetLabel(preset + " " + std::to_string(state.range(1)) + " s");
  const auto config = adcs::control::LoadControllerConfig(kDeploy + "controllers/" + preset + ".yaml");
  const auto law = adcs::control::MakeLaw(config, adcs::offline::ReferenceOf(sc), sc.control_period_s);
  for (auto _ : state) {
    benchmark::DoNotOptimize(adcs::offline::RunClosedLoop(sc, *law));
  }
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(sc.ControlPeriods()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(ClosedLoopRun)
    ->ArgsProduct({benchmark::CreateDenseRange(0, kLastLaw, 1), {200}})
    ->Args({0, 2000})
    ->Args({kLastLaw, 2000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
