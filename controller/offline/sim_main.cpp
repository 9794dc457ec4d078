// adcs_sim: runs one scenario with one controller preset in one process and writes the time
// series (CSV) and the metrics (JSON, with each metric's definition).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>

#include "adcs/common/cli_parse.h"
#include "adcs/config/yaml_reader.h"
#include "adcs/control/controller_config.h"
#include "adcs/offline/closed_loop.h"

int main(int argc, char** argv) {
  CLI::App app{"adcs_sim: the paper's closed loop (plant + sliding-mode law) in one process"};
  std::string scenario_path = "deploy/scenarios/nominal.yaml";
  std::string controller_path = "deploy/controllers/pd_smc.yaml";
  std::string csv_path;
  std::string metrics_path;
  double csv_every_s = 0.1;
  double rate_hz = 0.0;
  double duration_s = 0.0;
  app.add_option("-s,--scenario", scenario_path, "scenario YAML")->capture_default_str();
  app.add_option("-c,--controller", controller_path, "controller preset YAML")
      ->capture_default_str();
  app.add_option("--csv", csv_path, "write the time series here");
  app.add_option("--csv-every", csv_every_s, "CSV row spacing [s]; 0 = every plant step")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--metrics", metrics_path, "write the metrics JSON here (default: stdout only)");
  app.add_option("--rate-hz", rate_hz,
                 "control rate [Hz], 50..1000, as the rig's --rate-hz (the same period); "
                 "default: the scenario's control_period_s, else every plant step")
      ->check(CLI::Range(50.0, 1000.0));
  app.add_option("--duration", duration_s, "override the scenario's duration [s]")
      ->check(CLI::PositiveNumber);
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  try {
    adcs::plant::Scenario scenario = adcs::plant::LoadScenario(scenario_path);
    if (rate_hz > 0.0) scenario.SetControlRate(rate_hz);
    if (duration_s > 0.0) scenario.duration_s = duration_s;
    if (!scenario.sensor_faults.empty()) {
      throw std::runtime_error(scenario_path + ": key 'sensor_faults': sensor faults are injected "
                               "by plant_sim on the rig (deploy/hil run --clock realtime); the "
                               "offline loop feeds the law the true state");
    }
    const adcs::control::ControllerConfig preset =
        adcs::control::LoadControllerConfig(controller_path);
    const auto law = adcs::control::MakeLaw(preset, adcs::offline::ReferenceOf(scenario),
                                            scenario.control_period_s);
    adcs::offline::ClosedLoopOptions options;
    options.csv_path = csv_path;
    options.csv_every_s = csv_every_s;
    const adcs::plant::Metrics metrics = adcs::offline::RunClosedLoop(scenario, *law, options);
    nlohmann::json report = adcs::plant::ToJson(metrics);
    report["scenario"] = {{"name", scenario.name}, {"file", scenario_path}};
    report["controller"] = {{"name", preset.name}, {"file", controller_path},
                            {"law", adcs::control::LawName(preset.law)}};
    if (!metrics_path.empty()) {
      std::ofstream out(metrics_path);
      out << report.dump(2) << "\n";
      if (!out) throw std::runtime_error("cannot write metrics to '" + metrics_path + "'");
    }
    std::cout << report["values"].dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
