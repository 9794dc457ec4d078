// monitor: watches every topic of the rig and reports rates, jitter, sample age, losses,
// deadline misses, loop timing and end-to-end latency; live once a second, files on exit.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <array>
#include <string>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/common/control_rate.h"
#include "adcs/dds/qos_file.h"
#include "adcs/dds/security_files.h"
#include "adcs/idl/topics.h"
#include "adcs/monitor/monitor_runner.h"
#include "adcs/rt/stop_signal.h"

int main(int argc, char** argv) {
  using namespace adcs::monitor;
  CLI::App app{"adcs-hil monitor: per-topic rate, jitter, age, losses and deadline misses, "
               "per-process loop timing, end-to-end latency. Never slows the rig (best-effort "
               "readers, own threads)."};
  std::string qos, monitor_qos, clock{"realtime"}, age_clock{"monotonic"}, log_level{"info"};
  MonitorNodeOptions node_options;
  node_options.participant.name = "monitor";
  MonitorStatsOptions stats_options;
  RunnerOptions runner;
  bool quiet = false, plain = false;
  app.add_option("--qos", qos, "rig QoS profile file (default $ADCS_QOS_PROFILE or deploy/qos/adcs_qos.xml)");
  app.add_option("--monitor-qos", monitor_qos, "monitor reader QoS file (default monitor/qos/monitor_qos.xml)");
  app.add_option("--transport", node_options.participant.profile, "participant profile: adcs_udp_loopback, adcs_shm, adcs_udp")
      ->capture_default_str();
  app.add_option("--domain", node_options.participant.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--wheel-telemetry-topic", node_options.wheel_telemetry_topic,
                 "wheel telemetry topic: adcs/wheel_telemetry, or adcs/wheel_telemetry_bus for the CAN wheels")
      ->capture_default_str();
  CLI::Option* satellite_option =
      app.add_option("--satellite", stats_options.satellite_id, "satellite id to watch")->capture_default_str();
  std::uint32_t satellites = 0;
  app.add_option("--satellites", satellites,
                 "watch satellites 1..N (1..64) instead of one: one row per satellite plus the "
                 "totals in monitor_satellites.csv, each satellite's files in satellite-K/")
      ->check(CLI::Range(1, 64))->excludes(satellite_option);
  std::string security_dir;
  std::string security_role = "monitor";
  CLI::Option* security_dir_option = app.add_option(
      "--security-dir", security_dir,
      "DDS Security: the folder deploy/security/make-pki.sh made (default: security off)");
  app.add_option("--security-role", security_role, "DDS Security: the identity in --security-dir")
      ->needs(security_dir_option)->capture_default_str();
  app.add_option("--clock", clock, "rig clock mode (picks the requested deadlines)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))->capture_default_str();
  app.add_option("--rate-hz", stats_options.rate_hz, "nominal sensor/control rate [Hz] (jitter reference)")
      ->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  app.add_option("--age-clock", age_clock, "monotonic: one host; realtime: across hosts with synchronised clocks")
      ->check(CLI::IsMember({"monotonic", "realtime"}))->capture_default_str();
  std::vector<std::string> hosts;
  app.add_option("--host", hosts, "PROCESS=HOST, once per process (plant_sim, controller, "
                 "wheel_bridge, monitor): where it runs; stamps of different hosts are compared "
                 "only as their clocks allow (default: all on one host)")
      ->each([](const std::string& v) {
        const auto eq = v.find('=');
        const std::string p = v.substr(0, eq);
        if (eq == std::string::npos || eq + 1 == v.size() ||
            (p != "plant_sim" && p != "controller" && p != "wheel_bridge" && p != "monitor")) {
          throw CLI::ValidationError("--host", "'" + v + "': PROCESS=HOST with PROCESS one of "
                                     "plant_sim, controller, wheel_bridge, monitor");
        }
      });
  app.add_option("--duration", runner.duration_s, "stop after this many seconds (0 = until SIGINT/SIGTERM) [s]")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--raw-limit", stats_options.raw_limit, "raw samples kept per topic for monitor_raw.csv (0 = none)")
      ->capture_default_str();
  app.add_option("--out", runner.out_dir, "folder for monitor_summary.json and the CSV logs")->capture_default_str();
  app.add_flag("--quiet", quiet, "no live summary");
  app.add_flag("--plain", plain, "live summary as plain lines even on a terminal");
  app.add_option("--log-level", log_level, "spdlog level")->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  spdlog::set_level(spdlog::level::from_str(log_level));
  stats_options.age_clock = age_clock == "realtime" ? AgeClock::kRealtime : AgeClock::kMonotonic;
  stats_options.clocks.synchronised = stats_options.age_clock == AgeClock::kRealtime;
  for (const std::string& h : hosts) {
    stats_options.clocks.host_of[h.substr(0, h.find('='))] = h.substr(h.find('=') + 1);
  }
  node_options.satellite_id = stats_options.satellite_id;
  node_options.satellites = satellites;
  stats_options.bus_wheels = node_options.wheel_telemetry_topic == adcs::idl::kMeasuredWheelTelemetryTopic;
  node_options.stream_profile = clock == "lockstep" ? adcs::idl::qos::kMonitorLockstepReader
                                                     : adcs::idl::qos::kMonitorRealtimeReader;
  runner.screen = quiet ? ScreenMode::kQuiet : plain ? ScreenMode::kPlain : ScreenMode::kAuto;
  try {
    if (!security_dir.empty()) {
      node_options.participant.security = adcs::dds::SecurityFilesIn(security_dir, security_role);
    }
    const std::string rig_qos = adcs::dds::ResolveQosFile(qos);
    adcs::dds::LoadQosFile(rig_qos);
    const std::string monitor_qos_file = ResolveMonitorQosFile(monitor_qos);
    adcs::dds::LoadQosFile(monitor_qos_file);
    // The monitor's readers request the rig's deadlines: the same two-period rule.
    const std::int64_t period_ns = adcs::ControlPeriodNs(stats_options.rate_hz);
    adcs::dds::CheckDeadlines(rig_qos, adcs::idl::qos::kControlLoopProfiles, period_ns);
    adcs::dds::CheckDeadlines(monitor_qos_file, adcs::idl::qos::kMonitorStreamProfiles, period_ns);
    adcs::rt::InstallStopHandlers();
    MonitorNode node(node_options);
    if (satellites > 0) {
      MonitorRunner monitor(node, stats_options, satellites, runner);
      spdlog::info("monitor: domain {}, transport {}, satellites 1..{} ({} bytes of statistics), "
                   "{} clock, age on {}", node_options.participant.domain_id,
                   node_options.participant.profile, satellites,
                   monitor.constellation()->MemoryBytes(), clock, Describe(stats_options.age_clock));
      monitor.Run(adcs::rt::StopRequested());
      return 0;
    }
    MonitorRunner monitor(node, stats_options, runner);
    spdlog::info("monitor: domain {}, transport {}, satellite {}, {} clock, age on {}",
                 node_options.participant.domain_id, node_options.participant.profile,
                 stats_options.satellite_id, clock, Describe(stats_options.age_clock));
    monitor.Run(adcs::rt::StopRequested());
  } catch (const std::exception& e) {
    spdlog::error("monitor: {}", e.what());
    return 1;
  }
  return 0;
}
