#include "adcs/offline/closed_loop.h"

#include <chrono>
#include <memory>

#include "adcs/plant/scenario_plant.h"
#include "adcs/plant/trajectory_csv.h"

namespace adcs::offline {

control::Reference ReferenceOf(const plant::Scenario& scenario) {
  return {scenario.q_IR, scenario.w_IR_B};
}

control::ControlInput MeasurementOf(const plant::PlantState& state) {
  return {state.q_IB(), state.w_IB_B(), state.h_w_B()};
}

plant::Metrics RunClosedLoop(const plant::Scenario& scenario, control::AttitudeLaw& law,
                             const ClosedLoopOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<plant::TrajectoryCsvWriter> csv;
  if (!options.csv_path.empty()) {
    csv = std::make_unique<plant::TrajectoryCsvWriter>(options.csv_path, scenario.plant_step_s,
                                                       options.csv_every_s);
  }
  plant::ScenarioPlant plant(scenario);
  plant::MetricsAccumulator metrics(scenario, options.weights);
  law.Reset();
  const int steps_per_period = scenario.StepsPerControlPeriod();
  const long periods = scenario.ControlPeriods();
  for (long k = 0; k < periods; ++k) {
    const control::ControlOutput out = law.Update(MeasurementOf(plant.state()));
    for (int j = 0; j < steps_per_period; ++j) {
      const plant::TrajectorySample sample =
          plant::SampleBeforeStep(plant, out.wheel_torque_cmd_nm, out.sliding_variable);
      metrics.Add(sample);
      if (csv) csv->Add(sample);
      plant.Advance(out.wheel_torque_cmd_nm);
    }
  }
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  return metrics.Finish(plant.state(), wall.count());
}

}  // namespace adcs::offline
