// controller: the attitude law as a separate process, closing the loop over Fast DDS.
#include <CLI/CLI.hpp>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/exit_codes.h"
#include "adcs/dds/qos_file.h"
#include "adcs/monitor/monitor_node.h"
#include "controller_node.h"
#include "multisat_controller_node.h"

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
                 "realtime: wake this long after each sensor instant of the plant (--phase-lock clock) or after each sample's arrival (arrival) [µs]")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  std::string phase_lock{"clock"};
  app.add_option("--phase-lock", phase_lock,
                 "realtime: clock = phase after the plant's sensor instants (plant on this host); "
                 "arrival = after the samples' arrival (plant on another host)")
      ->capture_default_str()->check(CLI::IsMember({"clock", "arrival"}));
  app.add_flag("--standby", options.standby,
               "hot standby (realtime): publish commands with a lower ownership strength; the "
               "readers use them only while the primary controller's are missing");
  std::string record_qos;
  app.add_option("--record", options.record_file,
                 "lockstep: record the loop's own topics (sensor sets, commands) into this MCAP "
                 "file with this process's participant (monitor/recorder/README.md)");
  app.add_option("--record-qos", record_qos,
                 "with --record: QoS file with the recorder_* reader profiles (default "
                 "monitor/qos/monitor_qos.xml above the executable)");
  std::uint32_t satellites = 1;
  app.add_option("--satellites", satellites,
                 "the laws of satellites --satellite .. --satellite + N - 1 in this one process "
                 "(realtime); --scenario may then be a comma-separated list, entry i mod its "
                 "length for the i-th; satellite K's stats in DIR(--stats)/satellite-K/")
      ->capture_default_str()->check(CLI::Range(1U, 1000U));
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  if (phase_lock == "arrival") options.phase_lock = adcs::controller::ControllerOptions::PhaseLock::kArrival;
  return adcs::dds::RunMain("controller", [&] {
    adcs::dds::SetUpRig(options.rig);
    if (!options.record_file.empty()) {
      adcs::dds::LoadQosFile(adcs::monitor::ResolveMonitorQosFile(record_qos));
    }
    if (satellites > 1) {
      adcs::controller::MultisatControllerNode node(options, satellites);
      return node.Run();
    }
    adcs::controller::ControllerNode node(options);
    return node.Run();
  });
}
