// adcs_replay: the plant's part of a lockstep run, played from a recording. It sends the
// recorded sensor sets of one satellite to a controller in their recorded order, one per step
// (each once its predecessor is answered), and compares the controller's commands with the
// recorded ones: replay.csv (both, per step) and replay_report.json (identical, or the first
// divergence and the largest difference). deploy/hil replay starts it and the controller.
// Exit 0: identical; 4: the commands diverged; 1, 2, 3 as every rig process (exit_codes.h).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/endpoints.h"
#include "adcs/dds/exit_codes.h"
#include "adcs/dds/rig_options.h"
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

void WriteCsv(const std::string& path, const adcs::replay::Recording& recording,
              const std::vector<adcs::replay::ReplayedStep>& steps) {
  std::ofstream csv(path);
  csv << "seq,sim_time_s,recorded_x_nm,recorded_y_nm,recorded_z_nm,replayed_x_nm,replayed_y_nm,"
         "replayed_z_nm,recorded_safe_mode,replayed_safe_mode\n";
  for (const auto& s : steps) {
    const auto rec = recording.commands.find(s.seq);
    csv << s.seq << ',' << fmt::format("{:.17g}", s.sim_time_s);
    for (int axis = 0; axis < 3; ++axis) {
      csv << ',' << (rec == recording.commands.end()
                         ? std::string()
                         : fmt::format("{:.17g}", rec->second.wheel_torque_cmd_nm()[axis]));
    }
    for (int axis = 0; axis < 3; ++axis) {
      csv << ',' << fmt::format("{:.17g}", s.command.wheel_torque_cmd_nm()[axis]);
    }
    csv << ',' << (rec == recording.commands.end() ? "" : (rec->second.safe_mode() ? "1" : "0"))
        << ',' << (s.command.safe_mode() ? 1 : 0) << '\n';
  }
  if (!csv) throw std::runtime_error("cannot write " + path);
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
  const auto discovery_end = std::chrono::steady_clock::now() +
                             std::chrono::duration<double>(options.rig.discovery_timeout_s);
  while (sets.matched() == 0 || commands.matched() == 0) {
    if (std::chrono::steady_clock::now() > discovery_end) {
      throw adcs::dds::DiscoveryTimeout(fmt::format(
          "no controller of satellite {} appeared on DDS domain {} within {:.1f} s", satellite,
          options.rig.participant.domain_id, options.rig.discovery_timeout_s));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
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
  WriteCsv(options.out_dir + "/replay.csv", recording, steps);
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
  if (c.first) {
    report["first_divergence"] = {{"seq", c.first->seq},
                                  {"sim_time_s", c.first->sim_time_s},
                                  {"axis", c.first->axis < 0 ? "safe_mode"
                                                             : std::string(1, "xyz"[c.first->axis])},
                                  {"recorded", c.first->recorded},
                                  {"replayed", c.first->replayed}};
  }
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_replay: a lockstep recording's sensor sets into a controller, its commands "
               "compared with the recorded ones"};
  ReplayOptions options;
  adcs::dds::AddRigOptions(app, options.rig);
  app.add_option("--recording", options.recording, "recording.mcap of a lockstep run")
      ->required()->check(CLI::ExistingFile);
  app.add_option("-o,--out", options.out_dir, "folder for replay.csv and replay_report.json")
      ->required();
  app.add_option("--answer-timeout", options.answer_timeout_s,
                 "give up when a set is not answered within this [s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  int code = 0;
  const int rc = adcs::dds::RunMain("adcs_replay", [&] {
    adcs::dds::SetUpRig(options.rig);
    code = Replay(options);
    return adcs::dds::Outcome::kDone;
  });
  return rc != 0 ? rc : code;
}
