// plant_sim: the satellite and its wheels as a separate process over Fast DDS.
#include <CLI/CLI.hpp>

#include <map>
#include <string>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/exit_codes.h"
#include "multisat_plant_node.h"
#include "plant_node.h"

int main(int argc, char** argv) {
  CLI::App app{"plant_sim: the satellite plant of a scenario, closing the loop over Fast DDS"};
  adcs::plant_node::PlantOptions options;
  adcs::dds::AddRigOptions(app, options.rig);
  app.add_option("-s,--scenario", options.scenario_file, "scenario YAML")->capture_default_str();
  app.add_option("-o,--out", options.out_dir, "folder for trajectory.csv, metrics.json, "
                 "plant_stats.json")->capture_default_str();
  app.add_option("--csv-every", options.csv_every_s, "CSV row spacing [s]; 0 = every plant step")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--duration", options.duration_s, "override the scenario's duration [s]; 0 = keep")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--answer-timeout", options.answer_timeout_s,
                 "lockstep: give up when a step is not answered within this [s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--wait-for-observers", options.wait_for_observers,
                 "lockstep: before the first step, wait until this many readers (e.g. the "
                 "monitor) matched each of attitude, body rate and wheel telemetry; they are "
                 "written only while someone reads them")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--wait-for-set-observers", options.wait_for_set_observers,
                 "lockstep: before the first step, wait until the sensor set has this many "
                 "readers more than the command writers matched (the recorder)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  const std::map<std::string, adcs::plant_node::WheelSource> sources{
      {"model", adcs::plant_node::WheelSource::kModel}, {"bus", adcs::plant_node::WheelSource::kBus}};
  app.add_option("--wheel-source", options.wheel_source,
                 "model: the plant's own wheel model; bus: the wheels measured on the CAN bus "
                 "(wheel_bridge telemetry; in lockstep each period waits for the telemetry answering its command)")
      ->transform(CLI::CheckedTransformer(sources, CLI::ignore_case))->default_str("model");
  app.add_option("--measured-wheel-topic", options.measured_wheel_topic,
                 "bus mode: topic of the bridge's measured wheel telemetry")->capture_default_str();
  std::uint32_t satellites = 1;
  app.add_option("--satellites", satellites,
                 "the plants of satellites --satellite .. --satellite + N - 1 in this one process "
                 "(realtime, model wheels); --scenario may then be a comma-separated list, "
                 "entry i mod its length for the i-th; satellite K's files in OUT/satellite-K/")
      ->capture_default_str()->check(CLI::Range(1U, 1000U));
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  return adcs::dds::RunMain("plant_sim", [&] {
    adcs::dds::SetUpRig(options.rig);
    if (satellites > 1) {
      adcs::plant_node::MultisatPlantNode node(options, satellites);
      return node.Run();
    }
    adcs::plant_node::PlantNode node(options);
    return node.Run();
  });
}
