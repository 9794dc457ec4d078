#include "adcs/tuning/gain_tuner.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "adcs/config/yaml_reader.h"
#include "adcs/offline/closed_loop.h"

namespace adcs::tuning {

plant::Metrics Evaluate(const control::ControllerConfig& config, const plant::Scenario& scenario) {
  const std::unique_ptr<control::AttitudeLaw> law =
      control::MakeLaw(config, offline::ReferenceOf(scenario), scenario.control_period_s);
  return offline::RunClosedLoop(scenario, *law);
}

ObjectiveFactory CostObjective(const control::ControllerConfig& base,
                               const plant::Scenario& scenario, const ParameterSpace& space) {
  return [base, scenario, space]() -> Objective {
    // Each thread owns its copies: the config it edits, the scenario, the space.
    return [config = base, scenario, space](const std::vector<double>& x) mutable {
      config.gains = space.ToGains(x, config.gains);
      try {
        return Evaluate(config, scenario).cost_eq30;
      } catch (const std::invalid_argument&) {
        return kFailedCost;  // e.g. a fractional operator that cannot be built for this β
      } catch (const config::ConfigError&) {
        return kFailedCost;  // MakeLaw's form of the same, naming the preset
      }
    };
  };
}

TuningOutcome TuneGains(const control::ControllerConfig& base, const plant::Scenario& scenario,
                        const ParameterSpace& space, const MultiStartOptions& options,
                        const ProgressCallback& progress) {
  if (space.law() != base.law) {
    throw std::invalid_argument("parameter space is for " + std::string(LawName(space.law())) +
                                ", preset '" + base.name + "' is " +
                                std::string(LawName(base.law)));
  }
  const auto t0 = std::chrono::steady_clock::now();
  TuningOutcome out;
  out.starts = RunMultiStart(CostObjective(base, scenario, space), space.lower(), space.upper(),
                             options, progress);
  out.best = base;
  out.best.name = base.name + "_tuned";
  out.best.file.clear();
  out.best.gains = space.ToGains(Best(out.starts).optimum, base.gains);
  out.best_metrics = Evaluate(out.best, scenario);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void WriteStartLog(const std::string& path, const ParameterSpace& space,
                   const std::vector<StartResult>& starts) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot open start log '" + path + "' for writing");
  std::fprintf(f, "start");
  for (const auto& b : space.bands()) std::fprintf(f, ",x0_%s", b.name.c_str());
  for (const auto& b : space.bands()) std::fprintf(f, ",opt_%s", b.name.c_str());
  std::fprintf(f, ",cost_eq30,evaluations,status,kp_over_kd,effective_reaching_gain\n");
  for (const StartResult& r : starts) {
    std::fprintf(f, "%d", r.index);
    for (const double v : r.start) std::fprintf(f, ",%.10g", v);
    for (const double v : r.optimum) std::fprintf(f, ",%.10g", v);
    const NormalisedGains n = Normalise(space.law(), space.ToGains(r.optimum, {}));
    std::fprintf(f, ",%.10g,%d,%s,%.10g,%.10g\n", r.cost, r.evaluations, r.status.c_str(),
                 n.kp_over_kd, n.effective_reaching_gain);
  }
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) throw std::runtime_error("write failed on '" + path + "'");
}

std::string TunedPresetComment(const TuningOutcome& outcome, const plant::Scenario& scenario,
                               const ParameterSpace& space, const MultiStartOptions& options) {
  const StartResult& best = Best(outcome.starts);
  const NormalisedGains n = Normalise(space.law(), outcome.best.gains);
  std::ostringstream c;
  c.precision(8);
  c << "Tuned by adcs_tune (controller/tuning): eq. (30) minimised by " << options.starts
    << " random-start\n"
    << "NLopt Nelder-Mead runs (seed " << options.seed << ", max " << options.max_evaluations
    << " evaluations, xtol_rel " << options.xtol_rel << ", ftol_rel " << options.ftol_rel
    << ").\n"
    << "Scenario: " << scenario.name << " (" << scenario.file << "), plant step "
    << scenario.plant_step_s << " s, control period " << scenario.control_period_s << " s.\n"
    << "Best start " << best.index << ": cost_eq30 = " << outcome.best_metrics.cost_eq30
    << " (ITAE_w " << outcome.best_metrics.itae_rate << ", effort " << outcome.best_metrics.effort
    << ", ISE_w " << outcome.best_metrics.ise_rate << ", ITAE_q "
    << outcome.best_metrics.itae_attitude << ").\n"
    << "Bands:";
  for (const auto& b : space.bands()) c << " " << b.name << " [" << b.lower << ", " << b.upper << "]";
  if (space.fixed_kd()) c << "; kd fixed at " << *space.fixed_kd();
  c << ".\nThe optimum is a family: with sgn the law depends only on kp/kd = " << n.kp_over_kd
    << "\nand the effective reaching gain "
    << (control::IsPowerRate(space.law()) ? "k*kd^(alpha-1)" : "k") << " = "
    << n.effective_reaching_gain << " (controller/README.md, 'Tuning').\n";
  return c.str();
}

}  // namespace adcs::tuning
