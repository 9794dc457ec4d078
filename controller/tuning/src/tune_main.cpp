// adcs_tune: tunes a controller preset's gains on eq. (30) (multi-start NLopt Nelder–Mead).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <spdlog/spdlog.h>

#include "adcs/common/cli_parse.h"
#include "adcs/plant/scenario.h"
#include "adcs/tuning/gain_tuner.h"

namespace {

constexpr int kQuickStarts = 32;
constexpr int kFullStarts = 500;  // the paper's protocol (Section 4.1)

void PrintProgress(const std::string& name, const adcs::tuning::Progress& p) {
  std::fprintf(stderr, "[adcs_tune %s] %d/%d starts, best cost %.6g, elapsed %.0f s, ETA %.0f s\n",
               name.c_str(), p.done, p.total, p.best_cost, p.elapsed_s, p.eta_s);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_tune: minimise eq. (30) over a preset's gains within Table 2's bands"};
  std::string preset, scenario_path = "deploy/tuning/tuning_nominal_20ms.yaml", output, log_path;
  std::string sat_output, mode = "quick";
  std::optional<double> fixed_kd;
  adcs::tuning::MultiStartOptions o;
  int starts = 0;
  app.add_option("-c,--controller", preset, "base preset YAML (law, switching, operators)")
      ->required()->check(CLI::ExistingFile);
  app.add_option("-s,--scenario", scenario_path, "tuning scenario YAML")
      ->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("-o,--output", output, "write the tuned preset here")->required();
  app.add_option("--sat-output", sat_output,
                 "also write the tuned gains with saturation switching here");
  app.add_option("--log", log_path, "CSV log of every start");
  app.add_option("--mode", mode, "quick (32 starts) or full (500 starts, the paper's)")
      ->capture_default_str()->check(CLI::IsMember({"quick", "full"}));
  app.add_option("--starts", starts, "number of starts (overrides --mode)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed, "seed of the start points")->capture_default_str();
  app.add_option("--threads", o.threads, "worker threads, 0 = all cores")->capture_default_str();
  app.add_option("--max-evals", o.max_evaluations, "evaluations per start")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--xtol", o.xtol_rel, "relative x tolerance")->capture_default_str();
  app.add_option("--ftol", o.ftol_rel, "relative f tolerance")->capture_default_str();
  app.add_option("--fix-kd", fixed_kd, "hold K_D at this value (the optimum is a family)");
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  o.starts = starts > 0 ? starts : (mode == "full" ? kFullStarts : kQuickStarts);
  try {
    const auto base = adcs::control::LoadControllerConfig(preset);
    const auto scenario = adcs::plant::LoadScenario(scenario_path);
    const auto space = adcs::tuning::ParameterSpace::TableTwo(base.law, fixed_kd);
    spdlog::info("tuning {} ({}) in {}: {} starts, seed {}", base.name, preset, scenario_path,
                 o.starts, o.seed);
    const auto outcome = adcs::tuning::TuneGains(
        base, scenario, space, o,
        [&](const adcs::tuning::Progress& p) { PrintProgress(base.name, p); });
    const std::string comment = adcs::tuning::TunedPresetComment(outcome, scenario, space, o);
    adcs::control::SaveControllerConfig(outcome.best, output, comment);
    if (!sat_output.empty()) {
      auto sat = outcome.best;
      sat.name = base.name + "_sat_tuned";
      sat.switching.kind = adcs::control::SwitchingKind::kSaturation;
      adcs::control::SaveControllerConfig(sat, sat_output, comment + "Saturation switching, "
                                          "the same gains (one gain set per law, as Table 3).\n");
    }
    if (!log_path.empty()) adcs::tuning::WriteStartLog(log_path, space, outcome.starts);
    spdlog::info("best cost {:.6g} (kp {:.6g}, kd {:.6g}, k {:.6g}, beta {:.4g}, alpha {:.4g}); "
                 "{:.1f} s wall; wrote {}", outcome.best_metrics.cost_eq30, outcome.best.gains.kp,
                 outcome.best.gains.kd, outcome.best.gains.k, outcome.best.gains.beta,
                 outcome.best.gains.alpha, outcome.wall_time_s, output);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
