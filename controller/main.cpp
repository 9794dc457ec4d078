// controller: the attitude law as a separate process, closing the loop over Fast DDS.
#include <CLI/CLI.hpp>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/exit_codes.h"
#include "controller_node.h"

int main(int argc, char** argv) {
  CLI::App app{"controller: the sliding-mode attitude law in a real-time loop over Fast DDS"};
  adcs::controller::ControllerOptions options;
  adcs::dds::AddRigOptions(app, options.rig);
  app.add_option("-c,--controller", options.controller_file, "controller preset YAML")
      ->capture_default_str();
  app.add_option("-s,--scenario", options.scenario_file, "scenario YAML (its reference only)")
      ->capture_default_str();
  app.add_option("--stats", options.stats_file, "write counters and loop timing (JSON) here");
  app.add_option("--duration", options.duration_s, "stop after this long [s]; 0 = until signal")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--phase-us", options.phase_us,
                 "realtime: wake this long after each sensor instant of the plant [µs]")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  return adcs::dds::RunMain("controller", [&] {
    adcs::dds::SetUpRig(options.rig);
    adcs::controller::ControllerNode node(options);
    return node.Run();
  });
}
