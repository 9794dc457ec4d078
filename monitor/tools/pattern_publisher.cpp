// pattern_publisher: publishes the rig's sensor topics (and optionally commands) with a known
// pattern — dropped seqs, back-dated stamps, a pause — to check the monitor against; or, with
// --forge-lockstep-answers, races the controller in lockstep (a stranger steering the rig).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <thread>

#include "adcs/common/cli_parse.h"
#include "adcs/common/control_rate.h"
#include "adcs/dds/qos_file.h"
#include "adcs/monitor/pattern_source.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"

namespace {

// A stranger racing the controller in lockstep: it reads the plant's sensor sets and answers
// each at once with its own command (torque_nm on every wheel). The plant uses the first
// answer to a step that passes its checks, so without security it steers the rig.
class LockstepForger {
 public:
  LockstepForger(adcs::dds::Participant& p, std::uint32_t satellite_id, double torque_nm)
      : satellite_id_(satellite_id),
        torque_nm_(torque_nm),
        writer_(p, adcs::idl::kWheelTorqueCommandTopic, adcs::idl::qos::kLockstepWriter),
        reader_(p, adcs::idl::kSensorSetTopic, adcs::idl::qos::kLockstepReader,
                [this](const adcs::msg::SensorSet& set, const auto&, std::int64_t rx_mono_ns) {
                  Answer(set, rx_mono_ns);
                }) {}
  std::uint64_t answered() const noexcept { return answered_.load(std::memory_order_relaxed); }
  int plants_matched() const noexcept { return reader_.matched_total(); }

 private:
  void Answer(const adcs::msg::SensorSet& set, std::int64_t rx_mono_ns) noexcept {
    adcs::msg::SourceStamp made;
    made.seq(set.stamp().seq());
    made.mono_ns(adcs::rt::NowNs());
    made.real_ns(adcs::rt::RealNowNs());
    command_.satellite_id(satellite_id_);
    command_.stamp(made);
    command_.answers(set.stamp());
    command_.answers_rx_mono_ns(rx_mono_ns);
    command_.rate_seq(set.stamp().seq());
    command_.wheel_torque_cmd_nm({torque_nm_, torque_nm_, torque_nm_});
    if (writer_.Write(command_)) answered_.fetch_add(1, std::memory_order_relaxed);
  }

  std::uint32_t satellite_id_;
  double torque_nm_;
  adcs::msg::WheelTorqueCommand command_;  // the reader's listener thread only
  std::atomic<std::uint64_t> answered_{0};
  adcs::dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> writer_;
  adcs::dds::Reader<adcs::msg::SensorSetPubSubType> reader_;  // last: its listener uses the rest
};

}  // namespace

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
  std::uint32_t partition_of = 0;
  app.add_option("--partition-of", partition_of,
                 "publish in satellite K's DDS partition (default: --satellite's); with another "
                 "--satellite, samples of a wrong id reach satellite K's processes");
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
  bool forge = false;
  double forged_torque_nm = 0.1;
  app.add_flag("--forge-lockstep-answers", forge,
               "instead of the pattern: answer each of the plant's lockstep sensor sets at once "
               "with a command of --forged-torque on every wheel, racing the controller, for "
               "--seconds");
  app.add_option("--forged-torque", forged_torque_nm, "torque of each forged command [N m]")
      ->capture_default_str();
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  pattern.stamp_delay_ns = static_cast<std::int64_t>(delay_us * 1e3);
  participant.partition =
      adcs::dds::SatellitePartition(partition_of > 0 ? partition_of : pattern.satellite_id);
  try {
    adcs::dds::LoadQosFile(adcs::dds::ResolveQosFile(qos));
    adcs::rt::InstallStopHandlers();
    adcs::dds::Participant dds(participant);
    if (forge) {
      LockstepForger forger(dds, pattern.satellite_id, forged_torque_nm);
      spdlog::info("pattern_publisher: forging lockstep answers for satellite {}",
                   pattern.satellite_id);
      const auto end = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1e3));
      while (!adcs::rt::StopRequested().load() && std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      spdlog::info("pattern_publisher: {} sensor sets answered with forged commands ({} sensor "
                   "set writer(s) matched)", forger.answered(), forger.plants_matched());
      return 0;
    }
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
