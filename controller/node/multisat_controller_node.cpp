#include "multisat_controller_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "adcs/common/control_rate.h"
#include "adcs/common/satellite_files.h"
#include "adcs/config/scenario_reference.h"
#include "adcs/control/controller_config.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"

namespace adcs::controller {

MultisatControllerNode::MultisatControllerNode(const ControllerOptions& options,
                                               std::uint32_t satellites)
    : options_(options), count_(satellites), period_ns_(ControlPeriodNs(options.rig.rate_hz)) {
  const auto refuse = [&](const std::string& what) {
    throw std::invalid_argument("controller --satellites " + std::to_string(satellites) + ": " +
                                what + " (deploy/RIG.md, \"Two layouts\")");
  };
  if (options.standby) refuse("no --standby");
  if (!options.record_file.empty()) refuse("no --record");
  if (options.phase_lock != ControllerOptions::PhaseLock::kClock) refuse("--phase-lock clock only");
  if (options.phase_us * 1000 >= period_ns_) {
    throw std::invalid_argument("--phase-us must be less than the control period");
  }
  const control::ControllerConfig preset = control::LoadControllerConfig(options.controller_file);
  const std::vector<std::string> files = SatelliteFiles(options.scenario_file, satellites);
  satellites_.resize(satellites);
  for (std::uint32_t i = 0; i < satellites; ++i) {
    const config::ScenarioReference reference = config::LoadReference(files[i]);
    satellites_[i].id = options.rig.satellite_id + i;
    satellites_[i].law = control::MakeLaw(preset, {reference.q_IR, reference.w_IR_B},
                                          ControlPeriodS(options.rig.rate_hz));
  }
  dds::ParticipantOptions participant = dds::EffectiveParticipant(options.rig, "controller");
  for (std::uint32_t i = 1; i < satellites; ++i) {
    participant.more_partitions.push_back(dds::SatellitePartition(options.rig.satellite_id + i));
  }
  participant_ = std::make_unique<dds::Participant>(participant);
  const bool lockstep = options.rig.clock == dds::ClockMode::kLockstep;
  command_writer_ = std::make_unique<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>>(
      *participant_, idl::kWheelTorqueCommandTopic,
      lockstep ? idl::qos::kLockstepWriter : idl::qos::kRtCommandWriter);
  const dds::SatelliteRange range{satellites, options.rig.satellite_id};
  if (lockstep) {
    sets_ = std::make_unique<Demux<adcs::msg::SensorSetPubSubType, MeasuredSet>>(
        *participant_, idl::kSensorSetTopic, idl::qos::kLockstepReader, range, &SetOf,
        [this](std::uint32_t i, const MeasuredSet& m) { LockstepStep(i, m); });
    spdlog::info("controller: satellites {}..{} in one process, law {} ({}), {:.1f} Hz, lockstep",
                 satellites_.front().id, satellites_.back().id, preset.name,
                 satellites_.front().law->name(), options.rig.rate_hz);
    return;
  }
  attitude_ = std::make_unique<Demux<adcs::msg::AttitudePubSubType, MeasuredAttitude>>(
      *participant_, idl::kAttitudeTopic, idl::qos::kRtSensorReader, range, &AttitudeOf);
  rate_ = std::make_unique<Demux<adcs::msg::BodyRatePubSubType, MeasuredRate>>(
      *participant_, idl::kBodyRateTopic, idl::qos::kRtSensorReader, range, &RateOf);
  wheels_ = std::make_unique<Demux<adcs::msg::WheelTelemetryPubSubType, MeasuredWheels>>(
      *participant_, idl::kWheelTelemetryTopic, idl::qos::kRtSensorReader, range, &WheelsOf);
  max_age_ns_ = std::min({attitude_->deadline_ns(), rate_->deadline_ns(), wheels_->deadline_ns()});
  spdlog::info("controller: satellites {}..{} in one process, law {} ({}), {:.1f} Hz",
               satellites_.front().id, satellites_.back().id, preset.name,
               satellites_.front().law->name(), options.rig.rate_hz);
}

MultisatControllerNode::~MultisatControllerNode() {
  harness_.reset();  // the loop joined before the state its cycle uses goes
}

bool MultisatControllerNode::PlantMatched() const {
  if (sets_) return sets_->matched() > 0;
  return attitude_->matched() > 0 && rate_->matched() > 0 && wheels_->matched() > 0;
}

std::uint64_t MultisatControllerNode::MatchedDeadlineMisses() const {
  if (sets_) return sets_->matched_deadline_misses();
  return attitude_->matched_deadline_misses() + rate_->matched_deadline_misses() +
         wheels_->matched_deadline_misses();
}

std::uint64_t MultisatControllerNode::DeadlineMisses(std::uint32_t index) const {
  if (sets_) return sets_->deadline_misses(index);
  return attitude_->deadline_misses(index) + rate_->deadline_misses(index) +
         wheels_->deadline_misses(index);
}

dds::Outcome MultisatControllerNode::Run() {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration<double>(options_.rig.discovery_timeout_s);
  while (!PlantMatched() || command_writer_->matched() == 0) {
    if (rt::StopRequested().load()) return dds::Outcome::kStopped;
    if (std::chrono::steady_clock::now() > end) {
      throw dds::DiscoveryTimeout(fmt::format(
          "no plant_sim appeared on DDS domain {} within {:.1f} s (its sensor writers matched: "
          "{}; command readers: {})", options_.rig.participant.domain_id,
          options_.rig.discovery_timeout_s, PlantMatched() ? "all" : "not all",
          command_writer_->matched()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  spdlog::info("controller: plant matched");
  harness_ = std::make_unique<dds::NodeHarness>(*participant_, "controller",
                                                options_.rig.satellite_id, options_.rig.rt);
  harness_->OnChange(safe_episodes_, [this](std::uint64_t e) {
    spdlog::warn("controller: SAFE MODE (zero wheel torque) for satellite {}: inputs missing, "
                 "late or invalid (episodes of all satellites: {})",
                 last_safe_satellite_.load(std::memory_order_relaxed), e);
  });
  if (sets_) {
    harness_->LockMemory();  // lockstep: the listener answers each set
  } else {
    // As the controller's --phase-lock clock: phase_us after each of the plant's sensor instants.
    harness_->StartLoop({period_ns_, rt::LoopPhase{period_ns_, options_.phase_us * 1000},
                         std::size_t{1} << 20, [this](std::int64_t now_ns) { return Cycle(now_ns); }});
  }
  dds::NodeHarness::Supervision supervision;
  supervision.duration_s = options_.duration_s;
  supervision.tick = std::chrono::milliseconds(50);
  supervision.report = [this] {
    if (sets_) {
      sets_->ReportChanges();
      return;
    }
    attitude_->ReportChanges();
    rate_->ReportChanges();
    wheels_->ReportChanges();
  };
  supervision.deadline_misses = [this] { return MatchedDeadlineMisses(); };
  harness_->Supervise(supervision);
  harness_->Stop();
  {
    const std::lock_guard<std::mutex> lock(lockstep_mutex_);
    lockstep_stopped_ = true;  // lockstep: no set is answered past this point
  }
  std::uint64_t sent = 0;
  for (const Satellite& sat : satellites_) sent += sat.sent;
  const std::uint64_t foreign = sets_ ? sets_->foreign()
                                      : attitude_->foreign() + rate_->foreign() + wheels_->foreign();
  spdlog::info("controller: stopped after {} commands to {} satellites ({} safe episodes, {} "
               "samples of another satellite, {} deadline misses)", sent, count_,
               safe_episodes_.load(), foreign, MatchedDeadlineMisses());
  if (!options_.stats_file.empty()) WriteStats();
  dds::OutputsWritten();  // the rest is teardown
  return dds::Outcome::kDone;
}

// The loop thread: every satellite's law once, on its newest samples.
bool MultisatControllerNode::Cycle(std::int64_t intended_ns) noexcept {
  // Ages are judged when the cycle actually runs (as the controller).
  const std::int64_t now_ns = std::max(intended_ns, rt::NowNs());
  for (std::uint32_t i = 0; i < count_; ++i) ControlOne(satellites_[i], i, now_ns);
  return false;
}

void MultisatControllerNode::ControlOne(Satellite& sat, std::uint32_t index,
                                        std::int64_t now_ns) noexcept {
  const auto a = attitude_->latest(index).Load();
  const auto r = rate_->latest(index).Load();
  const auto w = wheels_->latest(index).Load();
  if (const std::uint64_t misses = DeadlineMisses(index); misses != sat.misses_seen) {
    sat.misses_seen = misses;
    sat.miss_time_ns = now_ns;
  }
  const auto fresh = [&](const auto& m) {
    return m && now_ns - m->rx_mono_ns <= max_age_ns_ && m->rx_mono_ns > sat.miss_time_ns;
  };
  control::ControlOutput out;
  const bool ok = fresh(a) && fresh(r) && fresh(w);
  if (ok) {
    if (sat.safe) sat.law->Reset();  // the memory from before the outage is not the present
    sat.safe = false;
    sat.controlled_once = true;
    out = sat.law->Update(InputOf(*a, *r, *w));
  } else {
    if (!sat.safe && sat.controlled_once) {
      ++sat.safe_episodes;
      last_safe_satellite_.store(sat.id, std::memory_order_relaxed);
      safe_episodes_.fetch_add(1, std::memory_order_relaxed);
    }
    sat.safe = true;
    ++sat.safe_commands;
  }
  command_.satellite_id(sat.id);
  FillCommand(command_, ++sat.seq, out, a.value_or(MeasuredAttitude{}), ok ? r->seq : 0, !ok);
  if (command_writer_->Write(command_)) ++sat.sent;
}

// Lockstep: satellite `index`'s answer to its sensor set m (as ControllerNode::LockstepStep).
void MultisatControllerNode::LockstepStep(std::uint32_t index, const MeasuredSet& m) {
  const std::lock_guard<std::mutex> lock(lockstep_mutex_);
  if (lockstep_stopped_) return;
  Satellite& sat = satellites_[index];
  if (m.attitude.seq == 1) sat.law->Reset();  // a (re)started plant begins at t = 0
  const control::ControlOutput out = sat.law->Update(InputOf(m.attitude, m.rate, m.wheels));
  command_.satellite_id(sat.id);
  FillCommand(command_, ++sat.seq, out, m.attitude, m.rate.seq, false);
  if (command_writer_->Write(command_)) ++sat.sent;
}

void MultisatControllerNode::WriteStats() const {
  const nlohmann::json timing = harness_->has_loop() ? harness_->TimingJson() : nlohmann::json();
  nlohmann::json per = nlohmann::json::array();
  const std::string dir = std::filesystem::path(options_.stats_file).parent_path().string();
  for (std::uint32_t i = 0; i < count_; ++i) {
    const Satellite& sat = satellites_[i];
    const nlohmann::json s = {{"process", "controller"},
                              {"satellite_id", sat.id},
                              {"clock", sets_ ? "lockstep" : "realtime"},
                              {"rate_hz", options_.rig.rate_hz},
                              {"commands", sat.sent},
                              {"safe_mode_commands", sat.safe_commands},
                              {"safe_mode_episodes", sat.safe_episodes},
                              {"deadline_misses", DeadlineMisses(i)},
                              {"sched", harness_->rt_report().Describe()},
                              {"shared_process", "../" + std::filesystem::path(options_.stats_file).filename().string()}};
    const std::string sat_dir = SatelliteDir(dir.empty() ? "." : dir, sat.id);
    std::filesystem::create_directories(sat_dir);
    dds::WriteJsonFile(sat_dir + "/controller_stats.json", s);
    per.push_back({{"id", sat.id},
                   {"commands", sat.sent},
                   {"safe_mode_episodes", sat.safe_episodes},
                   {"deadline_misses", DeadlineMisses(i)}});
  }
  const char* clock = sets_ ? "lockstep" : "realtime";
  nlohmann::json j = {
      {"process", "controller"},
      {"satellites", count_},
      {"first_id", options_.rig.satellite_id},
      {"clock", clock},
      {"rate_hz", options_.rig.rate_hz},
      {"phase_lock", "clock"},
      {"phase_us", options_.phase_us},
      {"safe_mode_episodes", safe_episodes_.load()},
      {"deadline_misses", MatchedDeadlineMisses()},
      {"foreign_samples", sets_ ? sets_->foreign()
                                : attitude_->foreign() + rate_->foreign() + wheels_->foreign()},
      {"rejected_samples",
       sets_ ? sets_->faults().total()
             : attitude_->faults().total() + rate_->faults().total() + wheels_->faults().total()},
      {"failed_writes", command_writer_->failed_writes()},
      {"sched", harness_->rt_report().Describe()},
      {"memory_locked", harness_->rt_report().memory_locked},
      {"timing", timing},
      {"per_satellite", per}};
  j.update(dds::ProcessUsageJson());
  dds::WriteJsonFile(options_.stats_file, j);
}

}  // namespace adcs::controller
