// recorder: every sample of every rig topic into one MCAP file, until SIGINT/SIGTERM
// (monitor/recorder/README.md). Never slows the rig (best-effort readers, bounded rings, own
// writer thread).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/qos_file.h"
#include "adcs/dds/security_files.h"
#include "adcs/monitor/monitor_node.h"
#include "adcs/recorder/recorder.h"
#include "adcs/rt/stop_signal.h"

int main(int argc, char** argv) {
  using namespace adcs::recorder;
  CLI::App app{"adcs-hil recorder: every sample of every rig topic, with its receive times and "
               "source timestamp, into one MCAP file (CDR messages, IDL schemas). Runs until "
               "SIGINT/SIGTERM, then writes the summary and exits 0."};
  RecorderOptions options;
  std::string qos, monitor_qos, clock{"realtime"}, compression{"zstd"}, log_level{"info"}, topic_set{"all"};
  app.add_option("--qos", qos, "rig QoS profile file (default $ADCS_QOS_PROFILE or deploy/qos/adcs_qos.xml)");
  app.add_option("--monitor-qos", monitor_qos,
                 "QoS file with the recorder_* reader profiles (default monitor/qos/monitor_qos.xml)");
  app.add_option("--transport", options.participant.profile,
                 "participant profile: adcs_udp_loopback, adcs_shm, adcs_udp")->capture_default_str();
  app.add_option("--domain", options.participant.domain_id, "DDS domain id")
      ->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--out", options.out_path, "the MCAP file to write (created or truncated)")->required();
  app.add_option("--can", options.can_interfaces,
                 "also record every frame of this CAN interface, with its kernel receive time "
                 "(channel can/IFACE; repeatable)");
  app.add_option("--satellites", options.satellites,
                 "record satellites 1..N only (1..64; default: every satellite id seen)")
      ->check(CLI::Range(1, 64));
  app.add_option("--clock", clock, "rig clock mode (picks the reader profiles' ownership)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))->capture_default_str();
  app.add_option("--topics", topic_set,
                 "all: every rig topic; loop (lockstep only): the loop's own topics (sensor sets, "
                 "commands, measured wheels, loop timing), not the attitude, body rate, wheel "
                 "telemetry and receipts a lockstep plant writes only while someone reads them")
      ->check(CLI::IsMember({"all", "loop"}))->capture_default_str();
  app.add_option("--compression", compression, "chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}))->capture_default_str();
  std::string security_dir, security_role{"monitor"};
  CLI::Option* security_dir_option = app.add_option(
      "--security-dir", security_dir,
      "DDS Security: the folder deploy/security/make-pki.sh made (default: security off)");
  app.add_option("--security-role", security_role,
                 "DDS Security: the identity in --security-dir (the monitor's may read every topic)")
      ->needs(security_dir_option)->capture_default_str();
  app.add_option("--log-level", log_level, "spdlog level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))->capture_default_str();
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  spdlog::set_level(spdlog::level::from_str(log_level));
  options.clock = clock == "lockstep" ? adcs::dds::ClockMode::kLockstep : adcs::dds::ClockMode::kRealtime;
  options.lockstep_loop_topics_only = topic_set == "loop";
  options.compression = compression == "none" ? adcs::mcap::Compression::kNone : adcs::mcap::Compression::kZstd;
  try {
    const std::filesystem::path out_dir = std::filesystem::absolute(options.out_path).parent_path();
    if (!std::filesystem::is_directory(out_dir)) {
      throw std::runtime_error("--out " + options.out_path + ": no folder " + out_dir.string());
    }
    if (!security_dir.empty()) {
      options.participant.security = adcs::dds::SecurityFilesIn(security_dir, security_role);
    }
    adcs::dds::LoadQosFile(adcs::dds::ResolveQosFile(qos));
    adcs::dds::LoadQosFile(adcs::monitor::ResolveMonitorQosFile(monitor_qos));
    adcs::rt::InstallStopHandlers();
    Recorder recorder(options);
    spdlog::info("recorder: domain {}, transport {}, {} clock, satellites {}, topics {}, into {} ({})",
                 options.participant.domain_id, options.participant.profile, clock,
                 options.satellites > 0 ? "1.." + std::to_string(options.satellites) : "all",
                 topic_set, options.out_path, compression);
    // One line each time more writers match a topic (deploy/hil waits for the controllers'
    // command writers before it starts a lockstep plant, so the first step is recorded too).
    const std::vector<adcs::recorder::ChannelCounts> topics = recorder.counts();
    std::vector<int> matched(topics.size(), 0);
    while (!adcs::rt::StopRequested().load()) {
      const std::vector<int> now = recorder.matched();
      for (std::size_t i = 0; i < now.size(); ++i) {
        if (now[i] > matched[i]) spdlog::info("recorder: {}: {} writer(s) matched", topics[i].topic, now[i]);
        matched[i] = now[i];
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    recorder.Stop();
  } catch (const std::exception& e) {
    spdlog::error("recorder: {}", e.what());
    return 1;
  }
  return 0;
}
