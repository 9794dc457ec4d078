// adcs_replay: the plant's part of a run, played from its recording, into a controller whose
// commands are compared with the recorded ones: replay.csv (both, per step) and
// replay_report.json (identical, or the first divergence and the largest difference).
// --clock lockstep: the recorded sensor sets of one satellite in their recorded order, one per
// step (each once its predecessor is answered). --clock realtime: the recorded attitude, body
// rate and wheel telemetry samples in their recorded order, each at its recorded publish time
// after the first (README.md here). deploy/hil replay starts it and the controller.
// Exit 0: identical; 4: the commands diverged; 1, 2, 3 as every rig process (exit_codes.h).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <variant>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/common/control_rate.h"
#include "adcs/dds/endpoints.h"
#include "adcs/dds/exit_codes.h"
#include "adcs/dds/rig_options.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"
#include "adcs/idl/names.h"
#include "recording.h"

namespace {

constexpr int kExitDiverged = 4;

struct ReplayOptions {
  adcs::dds::RigOptions rig;
  std::string recording;
  std::string out_dir;
  double answer_timeout_s{5.0};
};

// The newest command of the followed satellite, handed from the listener thread to the loop.
class AnswerBox {
 public:
  void Put(const adcs::msg::WheelTorqueCommand& c) {
    {
      std::lock_guard lock(mutex_);
      latest_ = c;
    }
    cv_.notify_one();
  }
  // The command answering set `seq`, or none within the timeout.
  std::optional<adcs::msg::WheelTorqueCommand> WaitFor(std::uint64_t seq, double timeout_s) {
    std::unique_lock lock(mutex_);
    const bool ok = cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
      return latest_ && latest_->answers().seq() == seq;
    });
    if (!ok) return std::nullopt;
    return latest_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<adcs::msg::WheelTorqueCommand> latest_;
};

void WriteCsv(const std::string& path,
              const std::map<std::uint64_t, adcs::msg::WheelTorqueCommand>& recorded,
              const std::vector<adcs::replay::ReplayedStep>& steps) {
  std::ofstream csv(path);
  csv << "seq,sim_time_s,recorded_x_nm,recorded_y_nm,recorded_z_nm,replayed_x_nm,replayed_y_nm,"
         "replayed_z_nm,recorded_safe_mode,replayed_safe_mode,recorded_rate_seq,replayed_rate_seq\n";
  for (const auto& s : steps) {
    const auto rec = recorded.find(s.seq);
    csv << s.seq << ',' << fmt::format("{:.17g}", s.sim_time_s);
    for (int axis = 0; axis < 3; ++axis) {
      csv << ',' << (rec == recorded.end()
                         ? std::string()
                         : fmt::format("{:.17g}", rec->second.wheel_torque_cmd_nm()[axis]));
    }
    for (int axis = 0; axis < 3; ++axis) {
      csv << ',' << fmt::format("{:.17g}", s.command.wheel_torque_cmd_nm()[axis]);
    }
    csv << ',' << (rec == recorded.end() ? "" : (rec->second.safe_mode() ? "1" : "0"))
        << ',' << (s.command.safe_mode() ? 1 : 0) << ','
        << (rec == recorded.end() ? std::string() : std::to_string(rec->second.rate_seq())) << ','
        << s.command.rate_seq() << '\n';
  }
  if (!csv) throw std::runtime_error("cannot write " + path);
}

// Waits until each of our endpoints has matched the controller's. Throws DiscoveryTimeout after
// --discovery-timeout.
template <typename... Endpoints>
void WaitForController(const ReplayOptions& options, const Endpoints&... endpoints) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration<double>(options.rig.discovery_timeout_s);
  while (!((endpoints.matched() > 0) && ...)) {
    if (std::chrono::steady_clock::now() > end) {
      throw adcs::dds::DiscoveryTimeout(fmt::format(
          "no controller of satellite {} appeared on DDS domain {} within {:.1f} s",
          options.rig.satellite_id, options.rig.participant.domain_id,
          options.rig.discovery_timeout_s));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// The report's first_divergence.
nlohmann::json DivergenceJson(const adcs::replay::Divergence& d) {
  return {{"seq", d.seq},
          {"sim_time_s", d.sim_time_s},
          {"axis", d.axis < 0 ? "safe_mode" : std::string(1, "xyz"[d.axis])},
          {"recorded", d.recorded},
          {"replayed", d.replayed}};
}

int Replay(const ReplayOptions& options) {
  namespace fs = std::filesystem;
  const std::uint32_t satellite = options.rig.satellite_id;
  const adcs::replay::Recording recording = adcs::replay::ReadRecording(options.recording, satellite);
  if (!recording.complete) {
    spdlog::warn("adcs_replay: {} is damaged ({}): replaying the {} sensor sets before it",
                 options.recording, recording.damage, recording.sensor_sets.size());
  }
  fs::create_directories(options.out_dir);

  adcs::dds::Participant participant(adcs::dds::EffectiveParticipant(options.rig, "plant_sim"));
  adcs::dds::Writer<adcs::msg::SensorSetPubSubType> sets(participant, adcs::idl::kSensorSetTopic,
                                                         adcs::idl::qos::kLockstepWriter);
  AnswerBox answers;
  adcs::dds::Reader<adcs::msg::WheelTorqueCommandPubSubType> commands(
      participant, adcs::idl::kWheelTorqueCommandTopic, adcs::idl::qos::kLockstepReader, satellite,
      [&](const adcs::msg::WheelTorqueCommand& c, const auto&, std::int64_t) { answers.Put(c); });
  WaitForController(options, sets, commands);
  spdlog::info("adcs_replay: controller matched; replaying {} sensor sets of satellite {} from {}",
               recording.sensor_sets.size(), satellite, options.recording);

  std::vector<adcs::replay::ReplayedStep> steps;
  steps.reserve(recording.sensor_sets.size());
  const auto start = std::chrono::steady_clock::now();
  for (adcs::msg::SensorSet set : recording.sensor_sets) {
    if (adcs::rt::StopRequested().load(std::memory_order_relaxed)) break;
    sets.Write(set);
    auto command = answers.WaitFor(set.stamp().seq(), options.answer_timeout_s);
    if (!command) {
      throw adcs::dds::PeerLost("controller", fmt::format(
          "no answer to sensor set seq {} (t = {} s) within {} s", set.stamp().seq(),
          set.sim_time_s(), options.answer_timeout_s));
    }
    steps.push_back({set.stamp().seq(), set.sim_time_s(), *command});
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const adcs::replay::Comparison c = adcs::replay::Compare(recording, steps);
  WriteCsv(options.out_dir + "/replay.csv", recording.commands, steps);
  nlohmann::json report{
      {"recording", options.recording},
      {"recording_complete", recording.complete},
      {"recording_damage", recording.damage},
      {"satellite", satellite},
      {"sensor_sets_recorded", recording.sensor_sets.size()},
      {"commands_recorded", recording.commands.size()},
      {"other_satellites_samples", recording.other_satellites},
      {"steps_replayed", steps.size()},
      {"steps_compared", c.compared},
      {"steps_without_recorded_command", c.missing_recorded},
      {"steps_differing", c.differing_steps},
      {"identical", !c.first.has_value()},
      {"max_abs_difference_nm", c.max_abs_difference_nm},
      {"wall_s", wall_s},
      {"first_divergence", nullptr}};
  if (c.first) report["first_divergence"] = DivergenceJson(*c.first);
  std::ofstream(options.out_dir + "/replay_report.json") << report.dump(2) << '\n';
  if (c.first) {
    spdlog::info("adcs_replay: {} steps replayed, {} compared: diverged first at seq {} (t = {} s, "
                 "{}): recorded {:.17g}, replayed {:.17g}; largest difference {:.3g} N m",
                 steps.size(), c.compared, c.first->seq, c.first->sim_time_s,
                 report["first_divergence"]["axis"].get<std::string>(), c.first->recorded,
                 c.first->replayed, c.max_abs_difference_nm);
    return kExitDiverged;
  }
  spdlog::info("adcs_replay: {} steps replayed, {} compared: identical", steps.size(), c.compared);
  return 0;
}

// Every command of the followed satellite, in the order received, from the listener thread.
class CommandLog {
 public:
  explicit CommandLog(std::size_t capacity) { commands_.reserve(capacity); }
  void Put(const adcs::msg::WheelTorqueCommand& c) {
    std::lock_guard lock(mutex_);
    commands_.push_back(c);
  }
  std::vector<adcs::msg::WheelTorqueCommand> Take() {
    std::lock_guard lock(mutex_);
    return std::move(commands_);
  }

 private:
  std::mutex mutex_;
  std::vector<adcs::msg::WheelTorqueCommand> commands_;
};

// Realtime: the recorded sensor samples at their recorded spacing (absolute sleeps from one
// start instant: no drift), the commands collected, then compared (CompareRealtime).
int ReplayRealtime(const ReplayOptions& options) {
  namespace fs = std::filesystem;
  using adcs::msg::Attitude;
  using adcs::msg::BodyRate;
  using adcs::msg::WheelTelemetry;
  const std::uint32_t satellite = options.rig.satellite_id;
  adcs::replay::RealtimeRecording recording =
      adcs::replay::ReadRealtimeRecording(options.recording, satellite);
  if (!recording.complete) {
    spdlog::warn("adcs_replay: {} is damaged ({}): replaying the {} samples before it",
                 options.recording, recording.damage, recording.samples.size());
  }
  fs::create_directories(options.out_dir);
  const std::vector<std::int64_t> offsets_ns = adcs::replay::SendOffsetsNs(recording);
  const std::int64_t period_ns = adcs::ControlPeriodNs(options.rig.rate_hz);
  // A sample written later than this after its due instant is counted late (a figure for the
  // report; the controller's arrival phase lock moves by an eighth of each arrival's error).
  const std::int64_t late_ns = period_ns / 4;

  adcs::dds::Participant participant(adcs::dds::EffectiveParticipant(options.rig, "plant_sim"));
  const std::string profile = adcs::idl::qos::kRtSensorWriter;
  adcs::dds::Writer<adcs::msg::AttitudePubSubType> attitude(participant, adcs::idl::kAttitudeTopic, profile);
  adcs::dds::Writer<adcs::msg::BodyRatePubSubType> rate(participant, adcs::idl::kBodyRateTopic, profile);
  adcs::dds::Writer<adcs::msg::WheelTelemetryPubSubType> wheels(participant,
                                                                adcs::idl::kWheelTelemetryTopic, profile);
  // Room for a command a period over the recording's span, and twice the recorded count.
  CommandLog log(2 * recording.commands.size() + 2 * offsets_ns.back() / period_ns + 1024);
  adcs::dds::Reader<adcs::msg::WheelTorqueCommandPubSubType> commands(
      participant, adcs::idl::kWheelTorqueCommandTopic, adcs::idl::qos::kRtCommandReader, satellite,
      [&](const adcs::msg::WheelTorqueCommand& c, const auto&, std::int64_t) { log.Put(c); });
  WaitForController(options, attitude, rate, wheels, commands);
  // The controller matches our writers a moment after we match its readers (its loop starts
  // then): best-effort samples sent before would be lost.
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  spdlog::info("adcs_replay: controller matched; replaying {} samples of satellite {} ({:.2f} s) "
               "from {} in realtime", recording.samples.size(), satellite,
               static_cast<double>(offsets_ns.back()) * 1e-9, options.recording);

  std::uint64_t sent = 0, late = 0;
  std::int64_t max_late_ns = 0;
  std::vector<std::int64_t> sent_at_ns(recording.samples.size(), 0);  // when written
  const std::int64_t start_ns = adcs::rt::NowNs() + period_ns;
  for (std::size_t i = 0; i < recording.samples.size(); ++i) {
    if (adcs::rt::StopRequested().load(std::memory_order_relaxed)) break;
    const std::int64_t due_ns = start_ns + offsets_ns[i];
    adcs::rt::SleepUntil(due_ns);
    sent_at_ns[i] = adcs::rt::NowNs();
    const std::int64_t late_by_ns = sent_at_ns[i] - due_ns;
    if (late_by_ns > late_ns) ++late;
    max_late_ns = std::max(max_late_ns, late_by_ns);
    std::visit([&](auto& sample) {
      using T = std::decay_t<decltype(sample)>;
      if constexpr (std::is_same_v<T, Attitude>) attitude.Write(sample);
      if constexpr (std::is_same_v<T, BodyRate>) rate.Write(sample);
      if constexpr (std::is_same_v<T, WheelTelemetry>) wheels.Write(sample);
    }, recording.samples[i].sample);
    ++sent;
  }
  // The last sample's answers: ten periods (and 0.1 s at least) after it was due.
  adcs::rt::SleepUntil(start_ns + offsets_ns.back() + std::max(10 * period_ns, std::int64_t{100'000'000}));
  const double wall_s = static_cast<double>(adcs::rt::NowNs() - start_ns) * 1e-9;
  const std::vector<adcs::msg::WheelTorqueCommand> replayed = log.Take();

  std::map<std::uint64_t, std::int64_t> instant_sent_ns;  // each instant's first write, by seq
  for (std::size_t i = 0; i < sent; ++i) {
    const std::uint64_t seq =
        std::visit([](const auto& sample) { return sample.stamp().seq(); }, recording.samples[i].sample);
    instant_sent_ns.emplace(seq, sent_at_ns[i]);  // in send order: the first is the earliest
  }
  const adcs::replay::RealtimeComparison rc =
      adcs::replay::CompareRealtime(recording, replayed, instant_sent_ns);
  const adcs::replay::Comparison& c = rc.commands;
  if (rc.seqs_answered_replayed == 0) {
    throw adcs::dds::PeerLost("controller", fmt::format(
        "{} commands received, none answering one of the {} samples sent", replayed.size(), sent));
  }
  WriteCsv(options.out_dir + "/replay.csv", rc.first_recorded, rc.first_replayed);
  const bool identical = !c.first && c.compared > 0;
  const auto at = [](const std::vector<std::uint64_t>& v, std::optional<std::size_t> i) {
    return i && *i < v.size() ? nlohmann::json(v[*i]) : nlohmann::json(nullptr);
  };
  nlohmann::json report{
      {"clock", "realtime"},
      {"recording", options.recording},
      {"recording_complete", recording.complete},
      {"recording_damage", recording.damage},
      {"satellite", satellite},
      {"samples_recorded", recording.samples.size()},
      {"attitude_samples_recorded", recording.attitude_sim_time_s.size()},
      {"commands_recorded", recording.commands.size()},
      {"other_satellites_samples", recording.other_satellites},
      {"samples_sent", sent},
      {"samples_late", late},
      {"late_threshold_us", static_cast<double>(late_ns) * 1e-3},
      {"max_late_us", static_cast<double>(max_late_ns) * 1e-3},
      {"commands_replayed", replayed.size()},
      {"steps_replayed", rc.seqs_answered_replayed},
      {"steps_recorded", rc.seqs_answered_recorded},
      {"steps_compared", c.compared},
      {"steps_without_recorded_command", rc.seqs_replayed_only},
      {"steps_without_replayed_command", rc.seqs_recorded_only},
      {"steps_differing", c.differing_steps},
      {"commands_before_first_sample", {{"recorded", rc.before_first_sample_recorded},
                                        {"replayed", rc.before_first_sample_replayed}}},
      {"commands_not_one_instant", {{"recorded", rc.mixed_inputs_recorded},
                                    {"replayed", rc.mixed_inputs_replayed}}},
      {"commands_safe_mode", {{"recorded", rc.safe_mode_recorded},
                              {"replayed", rc.safe_mode_replayed}}},
      {"identical", identical},
      {"max_abs_difference_nm", c.max_abs_difference_nm},
      {"answered_sequence_identical", rc.answered_sequence_identical},
      {"answered_sequence_length", {{"recorded", rc.answered_recorded.size()},
                                    {"replayed", rc.answered_replayed.size()}}},
      {"answered_sequence_first_difference", nullptr},
      {"wall_s", wall_s},
      {"first_divergence", nullptr}};
  if (const auto i = rc.answered_sequence_first_difference) {
    report["answered_sequence_first_difference"] = {
        {"index", *i}, {"recorded", at(rc.answered_recorded, i)}, {"replayed", at(rc.answered_replayed, i)}};
  }
  if (c.first) report["first_divergence"] = DivergenceJson(*c.first);
  std::ofstream(options.out_dir + "/replay_report.json") << report.dump(2) << '\n';
  spdlog::info("adcs_replay: {} samples sent ({} late by more than {} us, at most {:.0f} us); "
               "{} seqs answered, {} compared, {} answered in the recording only, {} in the replay "
               "only; answered sequence {}", sent, late, late_ns / 1000,
               static_cast<double>(max_late_ns) * 1e-3, rc.seqs_answered_replayed, c.compared,
               rc.seqs_recorded_only, rc.seqs_replayed_only,
               rc.answered_sequence_identical
                   ? std::string("identical")
                   : fmt::format("differs from index {}", *rc.answered_sequence_first_difference));
  if (!identical) {
    if (c.first) {
      spdlog::info("adcs_replay: diverged first at seq {} (t = {} s, {}): recorded {:.17g}, "
                   "replayed {:.17g}; largest difference {:.3g} N m", c.first->seq,
                   c.first->sim_time_s, report["first_divergence"]["axis"].get<std::string>(),
                   c.first->recorded, c.first->replayed, c.max_abs_difference_nm);
    } else {
      spdlog::info("adcs_replay: no seq answered in both runs: nothing compared");
    }
    return kExitDiverged;
  }
  spdlog::info("adcs_replay: identical over the {} seqs answered in both runs", c.compared);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_replay: a recording's sensor stream into a controller (--clock lockstep: "
               "the sensor sets in turn; realtime: the sensor topics at their recorded spacing), "
               "its commands compared with the recorded ones"};
  ReplayOptions options;
  adcs::dds::AddRigOptions(app, options.rig);
  app.add_option("--recording", options.recording, "recording.mcap of the run")
      ->required()->check(CLI::ExistingFile);
  app.add_option("-o,--out", options.out_dir, "folder for replay.csv and replay_report.json")
      ->required();
  app.add_option("--answer-timeout", options.answer_timeout_s,
                 "lockstep: give up when a set is not answered within this [s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  int code = 0;
  const int rc = adcs::dds::RunMain("adcs_replay", [&] {
    adcs::dds::SetUpRig(options.rig);
    code = options.rig.clock == adcs::dds::ClockMode::kRealtime ? ReplayRealtime(options)
                                                                 : Replay(options);
    return adcs::dds::Outcome::kDone;
  });
  return rc != 0 ? rc : code;
}
