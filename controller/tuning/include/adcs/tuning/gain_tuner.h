#pragma once
/// @file
/// Tuning a controller preset's gains on eq. (30) in a scenario: the multi-start Nelder–Mead
/// over the law's ParameterSpace, each evaluation one offline closed-loop run.

#include <string>
#include <vector>

#include "adcs/control/controller_config.h"
#include "adcs/plant/metrics.h"
#include "adcs/plant/scenario.h"
#include "adcs/tuning/multi_start.h"
#include "adcs/tuning/parameter_space.h"

namespace adcs::tuning {

/// The closed-loop metrics of one preset in one scenario (law built for the scenario's
/// control period). Throws std::invalid_argument if the law cannot be built.
plant::Metrics Evaluate(const control::ControllerConfig& config, const plant::Scenario& scenario);

/// One eq. (30) evaluation per call, for one thread; gains outside what the law accepts give
/// kFailedCost.
ObjectiveFactory CostObjective(const control::ControllerConfig& base,
                               const plant::Scenario& scenario, const ParameterSpace& space);

struct TuningOutcome {
  std::vector<StartResult> starts;  ///< by start index
  control::ControllerConfig best;   ///< base with the best start's gains, name "<base>_tuned"
  plant::Metrics best_metrics;      ///< of `best` in the tuning scenario
  double wall_time_s{0.0};
};

/// Runs the protocol. Throws std::invalid_argument for bad options.
TuningOutcome TuneGains(const control::ControllerConfig& base, const plant::Scenario& scenario,
                        const ParameterSpace& space, const MultiStartOptions& options,
                        const ProgressCallback& progress = {});

/// Writes one CSV row per start: index, start point, optimum, cost, evaluations, status, and
/// the optimum's normalised gains. Throws std::runtime_error if the file cannot be written.
void WriteStartLog(const std::string& path, const ParameterSpace& space,
                   const std::vector<StartResult>& starts);

/// The '#' header of a tuned preset: cost, scenario, seed, starts, bands, normalised gains,
/// and how the family of optima is parametrised. Has no date, so reruns are byte-identical.
std::string TunedPresetComment(const TuningOutcome& outcome, const plant::Scenario& scenario,
                               const ParameterSpace& space, const MultiStartOptions& options);

}  // namespace adcs::tuning
