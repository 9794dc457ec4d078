// pattern_publisher: publishes the rig's sensor topics (and optionally commands) with a known
// pattern — dropped seqs, back-dated stamps, a pause — to check the monitor against.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "adcs/common/cli_parse.h"
#include "adcs/common/control_rate.h"
#include "adcs/dds/qos_file.h"
#include "adcs/monitor/pattern_source.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"

int main(int argc, char** argv) {
  CLI::App app{"Known-pattern publisher of the adcs-hil sensor topics (test and campaign tool)"};
  std::string qos;
  adcs::dds::ParticipantOptions participant;
  participant.name = "pattern_publisher";
  adcs::monitor::PatternOptions pattern;
  double rate_hz = 100.0, seconds = 10.0, delay_us = 0.0, pause_after_s = 0.0, pause_for_s = 0.0;
  int wait_readers = 0;
  app.add_option("--qos", qos, "rig QoS profile file");
  app.add_option("--transport", participant.profile, "participant profile")->capture_default_str();
  app.add_option("--domain", participant.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--satellite", pattern.satellite_id, "satellite id")->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "publishing rate [Hz]")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  app.add_option("--seconds", seconds, "how long to publish [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--drop-every", pattern.drop_every, "skip every seq that is a multiple of N (0 = none)")->capture_default_str();
  app.add_option("--delay-us", delay_us, "back-date the source stamps by this much [us]")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_flag("--with-commands", pattern.with_commands, "also publish torque commands answering each attitude");
  app.add_option("--pause-after", pause_after_s, "stop writing after this many seconds [s] (0 = never)")->capture_default_str();
  app.add_option("--pause-for", pause_for_s, "... for this long, then resume [s]")->capture_default_str();
  app.add_option("--wait-readers", wait_readers, "wait (10 s max) for this many readers per topic first")->capture_default_str();
  app.add_option("--ownership-strength", pattern.ownership_strength,
                 "ownership strength of every writer (the rig's writers offer 10, a standby "
                 "controller 5; the stronger owns an EXCLUSIVE stream) [the profile's]");
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  pattern.stamp_delay_ns = static_cast<std::int64_t>(delay_us * 1e3);
  try {
    adcs::dds::LoadQosFile(adcs::dds::ResolveQosFile(qos));
    adcs::rt::InstallStopHandlers();
    adcs::dds::Participant dds(participant);
    adcs::monitor::PatternSource source(dds, pattern);
    if (wait_readers > 0 && !source.WaitForReaders(wait_readers, std::chrono::seconds(10))) {
      throw std::runtime_error("no reader matched within 10 s (discovery timeout)");
    }
    const auto period_ns = adcs::ControlPeriodNs(rate_hz);
    const std::int64_t start = adcs::rt::NowNs();
    const auto at = [start](double s) { return start + static_cast<std::int64_t>(s * 1e9); };
    std::int64_t next = start;
    while (!adcs::rt::StopRequested().load() && next < at(seconds)) {
      adcs::rt::SleepUntil(next);
      const bool paused = pause_after_s > 0.0 && next >= at(pause_after_s) &&
                          next < at(pause_after_s + pause_for_s);
      if (!paused) source.Step();
      next += period_ns;
    }
    spdlog::info("pattern_publisher: {} steps, {} written, {} dropped by the pattern",
                 source.seq(), source.written(), source.dropped());
  } catch (const std::exception& e) {
    spdlog::error("pattern_publisher: {}", e.what());
    return 1;
  }
  return 0;
}
