// wheel_bridge: torque commands (Fast DDS) to reaction-wheel CAN frames (SocketCAN) and wheel
// telemetry frames back to the WheelTelemetry topic.
#include <CLI/CLI.hpp>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/exit_codes.h"
#include "bridge_node.h"

int main(int argc, char** argv) {
  CLI::App app{"wheel_bridge: torque commands over Fast DDS to wheel CAN frames over SocketCAN "
               "(see wheel_bridge/README.md)"};
  adcs::wheel::BridgeOptions options;
  adcs::dds::AddRigOptions(app, options.rig);
  app.add_option("-i,--interface", options.interface, "CAN interface (vcan0, can0, ...)")
      ->capture_default_str();
  app.add_option("-p,--profile", options.profile_file, "wheel profile YAML (deploy/wheels/)")
      ->capture_default_str();
  app.add_option("--watchdog-ms", options.watchdog_ms,
                 "no valid torque command for this long -> zero torque [ms]")
      ->capture_default_str()->check(CLI::Range(1.0, 10000.0));
  app.add_option("--telemetry-timeout-ms", options.telemetry_timeout_ms,
                 "wheel silent for this long -> TIMEOUT fault [ms]")
      ->capture_default_str()->check(CLI::Range(1.0, 10000.0));
  app.add_option("--can-receive-buffer", options.can_receive_buffer_bytes,
                 "the CAN socket's receive queue [bytes]; 0 = the kernel default")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--telemetry-topic", options.telemetry_topic, "topic of the wheel telemetry")
      ->capture_default_str();
  app.add_option("--answer-timeout", options.answer_timeout_s,
                 "lockstep: longest wait for the wheels' answer to a command [s]")
      ->capture_default_str()->check(CLI::Range(0.01, 600.0));
  app.add_option("--stats", options.stats_file, "write counters, timing and latencies (JSON) here");
  app.add_option("--duration", options.duration_s, "stop after this long [s]; 0 = until signal")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  return adcs::dds::RunMain("wheel_bridge", [&] {
    adcs::dds::SetUpRig(options.rig);
    adcs::wheel::BridgeNode node(options);
    return node.Run();
  });
}
