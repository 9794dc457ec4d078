#pragma once
/// @file
/// The closed loop in one process: the scenario's plant and a law, the law stepped every
/// control period on the true state, its command held over the plant steps in between. The
/// distributed rig in lockstep reproduces this loop to round-off.

#include <functional>
#include <string>

#include "adcs/control/attitude_law.h"
#include "adcs/plant/metrics.h"
#include "adcs/plant/scenario.h"

namespace adcs::offline {

struct ClosedLoopOptions {
  /// Write the time series here ("" = none); every_s = 0 keeps every plant step.
  std::string csv_path;
  double csv_every_s{0.0};
  plant::CostWeights weights;
};

/// Runs the whole scenario. Resets the law first. Throws only for I/O set-up (the CSV file).
plant::Metrics RunClosedLoop(const plant::Scenario& scenario, control::AttitudeLaw& law,
                             const ClosedLoopOptions& options = {});

/// The law's Reference for a scenario.
control::Reference ReferenceOf(const plant::Scenario& scenario);

/// The measurement the law gets from a plant state (perfect sensors).
control::ControlInput MeasurementOf(const plant::PlantState& state);

}  // namespace adcs::offline
